#pragma once
// GDAL reports many problems (an unknown CRS in a GeoJSON file, a corrupt GeoPackage page)
// through its error handler and then carries on with a default; by default they are only
// printed. GdalErrorCapture, alive for the duration of one GDAL call sequence, collects
// them so the caller can fail loudly instead of producing a silently wrong map.

#include <string>
#include <vector>

namespace spf
{
/** Registers GDAL's drivers once (thread-safe, cheap after the first call). */
void ensureGdalRegistered();

/** Installs a thread-local GDAL error handler for its lifetime (RAII); restores the
 * previous handler on destruction. Not copyable: one capture per scope. */
class GdalErrorCapture
{
   public:
	GdalErrorCapture();
	~GdalErrorCapture();
	GdalErrorCapture(const GdalErrorCapture&) = delete;
	GdalErrorCapture& operator=(const GdalErrorCapture&) = delete;

	/** Failures (CE_Failure, CE_Fatal) reported since construction or the last take. */
	const std::vector<std::string>& failures() const { return m_failures; }
	/** Warnings (CE_Warning) reported since construction. */
	const std::vector<std::string>& warnings() const { return m_warnings; }

	/** Throws spf::Error("<context>: <failures joined>") if any failure was reported, then
	 * clears the failures. */
	void throwIfFailed(const std::string& context);

	/** All failures in one line ("" if none). */
	std::string failureText() const;

   private:
	static void handler(int errClass, int errNo, const char* msg);
	std::vector<std::string> m_failures;
	std::vector<std::string> m_warnings;
};
}  // namespace spf
