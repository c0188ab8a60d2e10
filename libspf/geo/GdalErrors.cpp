#include "libspf/geo/GdalErrors.h"

#include <cpl_error.h>
#include <gdal.h>

#include <mutex>

#include "libspf/core/Error.h"

namespace spf
{
void ensureGdalRegistered()
{
	static std::once_flag once;
	std::call_once(once, [] { GDALAllRegister(); });
}

GdalErrorCapture::GdalErrorCapture()
{
	CPLPushErrorHandlerEx(
		[](CPLErr cls, CPLErrorNum no, const char* msg) { handler(static_cast<int>(cls), no, msg); },
		this);
}

GdalErrorCapture::~GdalErrorCapture() { CPLPopErrorHandler(); }

void GdalErrorCapture::handler(int errClass, int /*errNo*/, const char* msg)
{
	auto* self = static_cast<GdalErrorCapture*>(CPLGetErrorHandlerUserData());
	if (!self) return;
	const std::string text = msg ? msg : "(no message)";
	if (errClass == CE_Failure || errClass == CE_Fatal)
		self->m_failures.push_back(text);
	else if (errClass == CE_Warning)
		self->m_warnings.push_back(text);
	// CE_Debug / CE_None: GDAL's debug chatter, not a problem with the data.
}

std::string GdalErrorCapture::failureText() const
{
	std::string out;
	for (const auto& f : m_failures)
	{
		if (!out.empty()) out += "; ";
		out += f;
	}
	return out;
}

void GdalErrorCapture::throwIfFailed(const std::string& context)
{
	if (m_failures.empty()) return;
	const std::string text = failureText();
	m_failures.clear();
	throw Error(context + ": " + text);
}
}  // namespace spf
