#include "libspf/gps/GpsNoise.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "libspf/core/Error.h"
#include "libspf/core/NumericRange.h"

namespace spf
{
namespace
{
// CEP (median radial error) of a circular Gaussian = sigma * sqrt(2 ln 2).
const double kCepPerSigma = std::sqrt(2.0 * std::log(2.0));

double parseNumber(const std::string& spec, const std::string& text)
{
	char* end = nullptr;
	const double v = std::strtod(text.c_str(), &end);
	if (text.empty() || end == text.c_str() || *end != '\0' || !std::isfinite(v))
		throw Error("GPS noise '" + spec + "': not a finite number: '" + text + "'");
	return v;
}

std::vector<std::string> splitCommas(const std::string& s)
{
	std::vector<std::string> out;
	std::string item;
	std::istringstream ss(s);
	while (std::getline(ss, item, ',')) out.push_back(item);
	if (!s.empty() && s.back() == ',') out.emplace_back();
	return out;
}
}  // namespace

double GpsNoiseParams::effectiveStatedSigma() const
{
	if (statedSigma >= 0) return statedSigma;
	switch (kind)
	{
		case Kind::None: return noneStatedSigma;
		case Kind::Iid: return iidSigma;
		case Kind::GaussMarkov: return std::hypot(whiteSigma, biasSigma);
	}
	return noneStatedSigma;
}

std::string GpsNoiseParams::describe() const
{
	std::ostringstream s;
	switch (kind)
	{
		case Kind::None: s << "none"; break;
		case Kind::Iid: s << "iid:" << iidSigma * kCepPerSigma; break;
		case Kind::GaussMarkov:
			s << "gm:white=" << whiteSigma << ",bias=" << biasSigma << ",tau=" << biasTau
			  << ",outlier_rate=" << outlierRate << ",outlier_dof=" << outlierDof
			  << ",outlier_scale=" << outlierScale;
			break;
	}
	if (statedSigma >= 0) s << (kind == Kind::None ? ":" : ",") << "stated=" << statedSigma;
	return s.str();
}

// A GPS error beyond a kilometre is no receiver's: such a value is a typo (1e300 would put
// the fixes off the planet and give NaN positions).
constexpr double kMaxSigmaM = 1000;

void validate(const GpsNoiseParams& p)
{
	const OptionCheck require("GPS noise '" + p.describe() + "'");
	require(std::isfinite(p.statedSigma) && p.statedSigma <= kMaxSigmaM, "stated sigma must be finite and <= 1000 m");
	require(p.noneStatedSigma > 0 && p.noneStatedSigma <= kMaxSigmaM, "RTK stated sigma must be > 0 and <= 1000 m");
	if (p.kind == GpsNoiseParams::Kind::Iid)
		require(p.iidSigma >= 0 && p.iidSigma <= kMaxSigmaM, "CEP must be >= 0 and <= 1000 m");
	if (p.kind == GpsNoiseParams::Kind::GaussMarkov)
	{
		require(p.whiteSigma >= 0 && p.whiteSigma <= kMaxSigmaM, "white sigma must be >= 0 and <= 1000 m");
		require(p.biasSigma >= 0 && p.biasSigma <= kMaxSigmaM, "bias sigma must be >= 0 and <= 1000 m");
		require(p.biasTau > 0 && p.biasTau <= 1e6, "bias tau must be > 0 s and <= 10^6 s");
		require(p.outlierRate >= 0 && p.outlierRate <= 1, "outlier rate must be in [0, 1]");
		require(p.outlierDof > 0 && p.outlierDof <= 1e6, "outlier dof must be > 0 and <= 10^6");
		require(p.outlierScale >= 0 && p.outlierScale <= kMaxSigmaM, "outlier scale must be >= 0 and <= 1000 m");
	}
}

GpsNoiseParams parseGpsNoiseSpec(const std::string& spec)
{
	GpsNoiseParams p;
	const auto colon = spec.find(':');
	const std::string name = spec.substr(0, colon);
	std::vector<std::string> items;
	if (colon != std::string::npos) items = splitCommas(spec.substr(colon + 1));

	std::size_t first = 0;
	if (name == "none")
		p.kind = GpsNoiseParams::Kind::None;
	else if (name == "iid")
	{
		p.kind = GpsNoiseParams::Kind::Iid;
		if (items.empty() || items[0].find('=') != std::string::npos)
			throw Error("GPS noise '" + spec + "': iid needs a CEP in metres, e.g. iid:2.0");
		p.iidSigma = parseNumber(spec, items[0]) / kCepPerSigma;
		first = 1;
	}
	else if (name == "gm")
		p.kind = GpsNoiseParams::Kind::GaussMarkov;
	else
		throw Error("GPS noise '" + spec + "': unknown model '" + name + "' (use none, iid:CEP_M or gm)");

	for (std::size_t i = first; i < items.size(); ++i)
	{
		const auto eq = items[i].find('=');
		if (eq == std::string::npos)
			throw Error("GPS noise '" + spec + "': expected key=value, got '" + items[i] + "'");
		const std::string key = items[i].substr(0, eq);
		const double v = parseNumber(spec, items[i].substr(eq + 1));
		const bool gm = p.kind == GpsNoiseParams::Kind::GaussMarkov;
		if (key == "stated") p.statedSigma = v;
		else if (gm && key == "white") p.whiteSigma = v;
		else if (gm && key == "bias") p.biasSigma = v;
		else if (gm && key == "tau") p.biasTau = v;
		else if (gm && key == "outlier_rate") p.outlierRate = v;
		else if (gm && key == "outlier_dof") p.outlierDof = v;
		else if (gm && key == "outlier_scale") p.outlierScale = v;
		else throw Error("GPS noise '" + spec + "': unknown parameter '" + key + "' for model " + name);
	}
	if (p.statedSigma < 0 && p.statedSigma != -1)
		throw Error("GPS noise '" + spec + "': stated sigma must be >= 0");
	validate(p);
	return p;
}

GpsNoiseModel::GpsNoiseModel(const GpsNoiseParams& params, std::uint64_t seed)
	: m_params(params), m_rng(seed), m_studentT(params.kind == GpsNoiseParams::Kind::GaussMarkov ? params.outlierDof : 1.0)
{
	validate(m_params);
}

GpsNoiseSample GpsNoiseModel::sample(double t)
{
	if (!std::isfinite(t)) throw Error("GPS noise: non-finite timestamp");
	if (m_started && t < m_lastT)
		throw Error(
			"GPS noise: timestamps must not decrease (" + std::to_string(t) + " after " +
			std::to_string(m_lastT) + ")");

	GpsNoiseSample s;
	s.statedSigma = m_params.effectiveStatedSigma();
	switch (m_params.kind)
	{
		case GpsNoiseParams::Kind::None: break;
		case GpsNoiseParams::Kind::Iid:
			s.east = m_params.iidSigma * normal();
			s.north = m_params.iidSigma * normal();
			break;
		case GpsNoiseParams::Kind::GaussMarkov:
		{
			const double sb = m_params.biasSigma;
			if (!m_started)
			{
				// Start in the stationary distribution: no warm-up transient.
				m_biasE = sb * normal();
				m_biasN = sb * normal();
			}
			else
			{
				const double phi = std::exp(-(t - m_lastT) / m_params.biasTau);
				const double drive = sb * std::sqrt(std::max(0.0, 1.0 - phi * phi));
				m_biasE = phi * m_biasE + drive * normal();
				m_biasN = phi * m_biasN + drive * normal();
			}
			s.biasEast = m_biasE;
			s.biasNorth = m_biasN;
			s.east = m_biasE + m_params.whiteSigma * normal();
			s.north = m_biasN + m_params.whiteSigma * normal();
			// Always draw, so that the random stream (and thus every later fix) does not
			// depend on whether this one was an outlier.
			const double u = m_uniform(m_rng);
			const double te = m_studentT(m_rng), tn = m_studentT(m_rng);
			if (u < m_params.outlierRate)
			{
				s.outlier = true;
				s.east += m_params.outlierScale * te;
				s.north += m_params.outlierScale * tn;
			}
			break;
		}
	}
	m_started = true;
	m_lastT = t;
	return s;
}
}  // namespace spf
