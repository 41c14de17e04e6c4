// SPDX-License-Identifier: MIT
// A campaign specification read from a JSON file (nlohmann-json): the scenario, run count, seed
// and the dispersions, resolved against the scenario's nominal values by make_spec().
#pragma once

/// @file
/// Optional: only the users of this header need nlohmann-json (3.11; Debian nlohmann-json3-dev,
/// CMake package `nlohmann_json`, target `nlohmann_json::nlohmann_json`).
///
/// A campaign file (comments `//` and `/* */` are allowed):
/// ```json
/// {
///   "scenario": "two_mass_lyapunov",
///   "runs": 200, "seed": 1, "t_end": 660, "slosh_bound": 0.5,
///   "dispersions": {
///     "body.F":          {"normal":  {"sd_rel": 0.02, "min_rel": -0.06, "max_rel": 0.06}},
///     "modes[0].omega":  {"normal":  {"mean": 2.7, "sd": 0.1, "min": 2.3, "max": 3.1}},
///     "modes[0].zeta":   {"uniform": {"min": 0.0005, "max": 0.002}},
///     "x0.theta":        {"uniform": {"plus_minus": 0.01}},
///     "actuator.delta_bias": {"normal": {"mean": 0, "sd": 0.001}},
///     "modes[1].omega":  {"choice":  [3.9, 4.1, 4.3]},
///     "tank.damping_scale": {"lognormal": {"median": 1, "sigma": 0.35, "max": 4}},
///     "body.h1":         {"fixed": 1.2}
///   }
/// }
/// ```
/// Top-level keys: `scenario` (string, required), `runs` (integer > 0), `seed` (integer >= 0),
/// `t_end` (burn length [s], > 0), `slosh_bound` (> 0, in the state's units: m or rad),
/// `dispersions` (object; may be absent: the nominal run). Only `scenario` is required; a
/// program's command line overrides the others.
///
/// Each dispersion maps a parameter of the scenario (its name as Scenario::parameters lists it)
/// to an object with exactly one distribution key. Below, `nominal` is the parameter's nominal
/// value and `|nominal|` the scale of the relative (`_rel`) forms, which are refused when the
/// nominal value is 0.
/// - `fixed`: a number (the value of every run).
/// - `uniform`: `{"min": a, "max": b}` (absolute bounds, a < b), or `{"plus_minus": d}`
///   (nominal +- d, d > 0), or `{"plus_minus_rel": r}` (nominal +- r |nominal|, r > 0).
/// - `normal`: `mean` (default: nominal), `sd` (absolute, >= 0) or `sd_rel` (sd = sd_rel
///   |nominal|), exactly one of the two; optional truncation `min` / `max` (absolute) or
///   `min_rel` / `max_rel` (offsets from the mean: min = mean + min_rel |nominal|, so min_rel
///   is usually negative); not truncated by default.
/// - `lognormal`: `median` (> 0, default: nominal, which must then be > 0), `sigma` (the
///   standard deviation of the natural log, >= 0, required); optional truncation `min` (>= 0)
///   / `max` (absolute); not truncated by default (Distribution::lognormal).
/// - `choice`: a non-empty array of numbers, equally likely (Distribution::function).
///
/// Every error (the file cannot be read, invalid JSON with its line and column, a duplicate or
/// unknown key with the allowed ones, a value of the wrong type, an unknown parameter with the
/// scenario's list, an invalid distribution as DispersionSpec::add() reports it) is a
/// std::invalid_argument whose message starts with the file name, e.g.
/// "campaign.json: dispersions[body.F].normal.sd: expected a number, got string".

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "slosh/campaign/campaign.hpp"
#include "slosh/campaign/dispersion.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/core/files.hpp"

namespace slosh::campaign {

/// What a campaign file holds (see the file comment for the format).
struct CampaignFile {
  std::string scenario;               ///< e.g. "two_mass_lyapunov" (the program maps it)
  std::optional<long> runs;           ///< number of runs (> 0); the command line overrides
  std::optional<std::uint64_t> seed;  ///< the campaign's seed
  std::optional<double> t_end;        ///< burn length [s] (> 0)
  std::optional<double> slosh_bound;  ///< model-validity bound [m or rad] (> 0)
  /// The dispersions as written (an object, in the file's order; empty when absent), resolved
  /// against a Scenario by make_spec(). An ordered_json keeps the file's order, which becomes
  /// the order of the drawn-value columns.
  nlohmann::ordered_json dispersions = nlohmann::ordered_json::object();
  std::string source;  ///< the file name (or "<string>"), which prefixes every error message
};

namespace detail {

/// Throws std::invalid_argument("<field>: <what>").
[[noreturn]] inline void spec_error(std::string_view field, std::string_view what) {
  std::string msg(field);
  msg += ": ";
  msg += what;
  throw std::invalid_argument(msg);
}

/// "expected <what>, got <type>" naming the field.
[[noreturn]] inline void spec_type_error(std::string_view field, std::string_view expected,
                                         const nlohmann::ordered_json& j) {
  std::string got = j.type_name();
  if (j.is_primitive() && !j.is_null()) {  // the value too, e.g. 'got number 2.5'
    std::string v = j.dump();
    if (v.size() > 40) v = v.substr(0, 37) + "...";
    (got += ' ') += v;
  }
  spec_error(field, "expected " + std::string(expected) + ", got " + got);
}

/// Refuses every key of object `j` not in `allowed`, naming it and listing the allowed ones.
inline void spec_check_keys(std::string_view field, const nlohmann::ordered_json& j,
                            std::initializer_list<std::string_view> allowed) {
  for (const auto& item : j.items()) {
    bool known = false;
    for (std::string_view a : allowed) known = known || item.key() == a;
    if (known) continue;
    std::string list;
    for (std::string_view a : allowed) (list += list.empty() ? "" : ", ") += a;
    spec_error(std::string(field) + (field.empty() ? "" : ".") + item.key(),
               "unknown key (allowed: " + list + ")");
  }
}

/// A finite number.
inline double spec_number(std::string_view field, const nlohmann::ordered_json& j) {
  if (!j.is_number()) spec_type_error(field, "a number", j);
  const double v = j.get<double>();
  require_finite(field, v);
  return v;
}

/// The scale |nominal| of a relative form; refuses a nominal value of 0.
inline double spec_scale(std::string_view field, const Parameter& p) {
  if (p.nominal == 0.0)
    spec_error(field, "a relative form needs a nonzero nominal value, but the nominal value of " +
                          p.name + " is 0; give the absolute form instead");
  return std::abs(p.nominal);
}

/// The JSON parser's message without its "[json.exception.parse_error.101] " prefix.
inline std::string strip_json_exception_id(const char* what) {
  std::string s(what);
  if (!s.empty() && s.front() == '[') {
    const auto end = s.find("] ");
    if (end != std::string::npos) s.erase(0, end + 2);
  }
  return s;
}

inline Distribution spec_uniform(const std::string& field, const nlohmann::ordered_json& j,
                                 const Parameter& p) {
  if (!j.is_object()) spec_type_error(field, "an object", j);
  spec_check_keys(field, j, {"min", "max", "plus_minus", "plus_minus_rel"});
  const bool absolute = j.contains("min") || j.contains("max");
  const int forms = (absolute ? 1 : 0) + (j.contains("plus_minus") ? 1 : 0) +
                    (j.contains("plus_minus_rel") ? 1 : 0);
  if (forms != 1)
    spec_error(field, std::string(forms == 0 ? "needs" : "takes exactly one of") +
                          " min and max, plus_minus or plus_minus_rel");
  if (absolute) {
    if (!j.contains("min") || !j.contains("max"))
      spec_error(field, std::string("has ") + (j.contains("min") ? "min" : "max") + " without " +
                            (j.contains("min") ? "max" : "min"));
    return Distribution::uniform(spec_number(field + ".min", j["min"]),
                                 spec_number(field + ".max", j["max"]));
  }
  double half;
  if (j.contains("plus_minus")) {
    half = spec_number(field + ".plus_minus", j["plus_minus"]);
    require_positive(field + ".plus_minus", half);
  } else {
    const std::string f = field + ".plus_minus_rel";
    const double r = spec_number(f, j["plus_minus_rel"]);
    require_positive(f, r);
    half = r * spec_scale(f, p);
  }
  return Distribution::uniform(p.nominal - half, p.nominal + half);
}

inline Distribution spec_normal(const std::string& field, const nlohmann::ordered_json& j,
                                const Parameter& p) {
  if (!j.is_object()) spec_type_error(field, "an object", j);
  spec_check_keys(field, j, {"mean", "sd", "sd_rel", "min", "max", "min_rel", "max_rel"});
  const auto exclusive = [&](const char* a, const char* b) {
    if (j.contains(a) && j.contains(b))
      spec_error(field, std::string("takes ") + a + " or " + b + ", not both");
  };
  exclusive("sd", "sd_rel");
  exclusive("min", "min_rel");
  exclusive("max", "max_rel");
  const double mean = j.contains("mean") ? spec_number(field + ".mean", j["mean"]) : p.nominal;
  double sd;
  if (j.contains("sd")) {
    sd = spec_number(field + ".sd", j["sd"]);
    require_non_negative(field + ".sd", sd);
  } else if (j.contains("sd_rel")) {
    const std::string f = field + ".sd_rel";
    const double r = spec_number(f, j["sd_rel"]);
    require_non_negative(f, r);
    sd = r * spec_scale(f, p);
  } else {
    spec_error(field, "needs sd (absolute) or sd_rel (relative to |nominal|)");
  }
  const auto bound = [&](const char* abs_key, const char* rel_key, double none) {
    if (j.contains(abs_key)) return spec_number(field + "." + abs_key, j[abs_key]);
    if (j.contains(rel_key)) {
      const std::string f = field + "." + rel_key;
      return mean + spec_number(f, j[rel_key]) * spec_scale(f, p);
    }
    return none;
  };
  constexpr double inf = std::numeric_limits<double>::infinity();
  return Distribution::normal(mean, sd, bound("min", "min_rel", -inf),
                              bound("max", "max_rel", inf));
}

inline Distribution spec_lognormal(const std::string& field, const nlohmann::ordered_json& j,
                                   const Parameter& p) {
  if (!j.is_object()) spec_type_error(field, "an object", j);
  spec_check_keys(field, j, {"median", "sigma", "min", "max"});
  double median;
  if (j.contains("median")) {
    median = spec_number(field + ".median", j["median"]);
    require_positive(field + ".median", median);
  } else {
    median = p.nominal;
    if (!(median > 0.0))
      spec_error(field + ".median", "defaults to the nominal value of " + p.name + ", " +
                                        slosh::detail::format_value(median) +
                                        ", but a log-normal median must be > 0; give median");
  }
  if (!j.contains("sigma"))
    spec_error(field, "needs sigma (the standard deviation of the natural log, >= 0)");
  const double sigma = spec_number(field + ".sigma", j["sigma"]);
  require_non_negative(field + ".sigma", sigma);
  const double min = j.contains("min") ? spec_number(field + ".min", j["min"]) : 0.0;
  if (j.contains("min")) require_non_negative(field + ".min", min);
  const double max = j.contains("max") ? spec_number(field + ".max", j["max"])
                                       : std::numeric_limits<double>::infinity();
  return Distribution::lognormal(median, sigma, min, max);
}

inline Distribution spec_choice(const std::string& field, const nlohmann::ordered_json& j) {
  if (!j.is_array()) spec_type_error(field, "an array of numbers", j);
  if (j.empty()) spec_error(field, "needs at least one value");
  std::vector<double> values;
  std::string description = "choice(";
  for (std::size_t i = 0; i < j.size(); ++i) {
    values.push_back(spec_number(indexed(field, static_cast<long>(i)), j[i]));
    description += (i ? ", " : "") + slosh::detail::format_value(values.back());
  }
  description += ")";
  return Distribution::function(
      [values = std::move(values)](double u) {
        const auto n = values.size();
        const auto k = static_cast<std::size_t>(u * static_cast<double>(n));
        return values[k < n ? k : n - 1];
      },
      std::move(description));
}

/// The distribution of one dispersion entry `{"<kind>": ...}` of parameter p.
inline Distribution spec_distribution(const std::string& field, const nlohmann::ordered_json& j,
                                      const Parameter& p) {
  static constexpr const char* kKinds = "fixed, uniform, normal, lognormal, choice";
  if (!j.is_object())
    spec_type_error(field, std::string("an object with one distribution (") + kKinds + ")", j);
  spec_check_keys(field, j, {"fixed", "uniform", "normal", "lognormal", "choice"});
  if (j.size() != 1) {
    std::string keys;
    for (const auto& item : j.items()) (keys += keys.empty() ? "" : ", ") += item.key();
    spec_error(field, std::string("needs exactly one distribution (") + kKinds + "), got " +
                          (j.empty() ? "none" : std::to_string(j.size()) + ": " + keys));
  }
  const auto it = j.begin();
  const std::string& kind = it.key();
  const nlohmann::ordered_json& body = it.value();
  const std::string f = field + "." + kind;
  if (kind == "fixed") return Distribution::fixed(spec_number(f, body));
  if (kind == "uniform") return spec_uniform(f, body, p);
  if (kind == "normal") return spec_normal(f, body, p);
  if (kind == "lognormal") return spec_lognormal(f, body, p);
  return spec_choice(f, body);
}

inline CampaignFile parse_campaign_json_unprefixed(std::string_view text, std::string source) {
  using json = nlohmann::ordered_json;
  // Duplicate keys: nlohmann keeps one of them silently; a campaign file with a parameter
  // dispersed twice must not lose one, so the parser callback refuses them.
  struct Frame {
    std::vector<std::string> keys;
    std::string name;  // the key of this object in its parent ("" for the top level / arrays)
  };
  std::vector<Frame> frames;
  std::string last_key;
  // The field name of a child of `parent`: the last key, or "[]" for an array element.
  const auto child = [&](const std::string& parent) {
    if (last_key.empty()) return parent + "[]";
    if (parent == "dispersions") return parent + "[" + last_key + "]";
    return parent.empty() ? last_key : parent + "." + last_key;
  };
  const json::parser_callback_t callback = [&](int /*depth*/, json::parse_event_t event,
                                               json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        frames.push_back({{}, frames.empty() ? std::string() : child(frames.back().name)});
        last_key.clear();
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!frames.empty()) frames.pop_back();
        last_key.clear();
        break;
      case json::parse_event_t::key: {
        std::string key = parsed.get<std::string>();
        if (!frames.empty()) {
          Frame& f = frames.back();
          for (const std::string& k : f.keys)
            if (k == key)
              spec_error(f.name.empty() ? "top level" : f.name, "duplicate key \"" + key + "\"");
          f.keys.push_back(key);
        }
        last_key = std::move(key);
        break;
      }
      case json::parse_event_t::value:
        last_key.clear();
        break;
    }
    return true;
  };
  json doc;
  try {
    doc = json::parse(text.begin(), text.end(), callback, /*allow_exceptions=*/true,
                      /*ignore_comments=*/true);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw std::invalid_argument("invalid JSON: " + strip_json_exception_id(e.what()));
  }
  if (!doc.is_object()) spec_type_error("top level", "an object", doc);
  spec_check_keys("", doc, {"scenario", "runs", "seed", "t_end", "slosh_bound", "dispersions"});

  CampaignFile f;
  f.source = std::move(source);
  if (!doc.contains("scenario")) spec_error("scenario", "missing (the scenario's name)");
  if (!doc["scenario"].is_string()) spec_type_error("scenario", "a string", doc["scenario"]);
  f.scenario = doc["scenario"].get<std::string>();
  if (f.scenario.empty()) spec_error("scenario", "empty name");
  if (doc.contains("runs")) {
    const json& r = doc["runs"];
    if (r.is_number_unsigned()) {
      const auto v = r.get<std::uint64_t>();
      if (v > static_cast<std::uint64_t>(std::numeric_limits<long>::max()))
        throw_invalid("runs", static_cast<double>(v), "is too large");
      f.runs = static_cast<long>(v);
    } else if (r.is_number_integer()) {
      f.runs = r.get<long>();
    } else {
      spec_type_error("runs", "an integer", r);
    }
    if (*f.runs <= 0) throw_invalid("runs", static_cast<double>(*f.runs), "must be > 0");
  }
  if (doc.contains("seed")) {
    const json& s = doc["seed"];
    if (s.is_number_unsigned())
      f.seed = s.get<std::uint64_t>();
    else if (s.is_number_integer())
      throw_invalid("seed", s.get<double>(), "must be >= 0");
    else
      spec_type_error("seed", "an integer", s);
  }
  if (doc.contains("t_end")) {
    f.t_end = spec_number("t_end", doc["t_end"]);
    require_positive("t_end", *f.t_end);
  }
  if (doc.contains("slosh_bound")) {
    f.slosh_bound = spec_number("slosh_bound", doc["slosh_bound"]);
    require_positive("slosh_bound", *f.slosh_bound);
  }
  if (doc.contains("dispersions")) {
    if (!doc["dispersions"].is_object())
      spec_type_error("dispersions", "an object (parameter name -> distribution)",
                      doc["dispersions"]);
    f.dispersions = std::move(doc["dispersions"]);
  }
  return f;
}

/// Rethrows the std::invalid_argument of `body` with "<source>: " in front.
template <class F>
auto with_source(const std::string& source, F&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
}

}  // namespace detail

/// Parses a campaign specification from JSON text (format in the file comment).
/// @param source  names the text in the error messages (a file name).
/// @throws std::invalid_argument "<source>: <field>: <problem>" on invalid JSON (with its line
///         and column), an unknown or duplicate key, a value of the wrong type, a missing
///         scenario, runs <= 0, a negative seed, t_end or slosh_bound <= 0.
[[nodiscard]] inline CampaignFile parse_campaign_json(std::string_view text,
                                                      std::string source = "<string>") {
  const std::string src = source;
  return detail::with_source(
      src, [&] { return detail::parse_campaign_json_unprefixed(text, std::move(source)); });
}

/// Reads and parses a campaign file; as parse_campaign_json() with the file name as source.
/// @throws std::invalid_argument also when the file cannot be read.
[[nodiscard]] inline CampaignFile read_campaign_file(const std::filesystem::path& path) {
  return parse_campaign_json(read_text_file(path, "campaign file"), path.string());
}

/// Resolves the file's dispersions against a scenario: parameter names must be the scenario's,
/// relative forms scale by |nominal| and defaults take the nominal value (file comment). The
/// specification keeps the file's order.
/// @throws std::invalid_argument "<source>: dispersions[<name>]...: <problem>" on an unknown
///         parameter (listing the scenario's), a malformed entry or an invalid distribution.
[[nodiscard]] inline DispersionSpec make_spec(const CampaignFile& file, const Scenario& scenario) {
  return detail::with_source(file.source, [&] {
    if (!file.dispersions.is_object())
      detail::spec_type_error("dispersions", "an object", file.dispersions);
    DispersionSpec spec;
    for (const auto& item : file.dispersions.items()) {
      const std::string& name = item.key();
      const long i = scenario.find(name);
      if (i < 0) {  // the message of check_parameters(), listing the scenario's parameters
        DispersionSpec unknown;
        unknown.add(name, Distribution::fixed(0.0));
        check_parameters(scenario, unknown);
      }
      const std::string field = "dispersions[" + name + "]";
      spec.add(name, detail::spec_distribution(field, item.value(),
                                               scenario.parameters[static_cast<std::size_t>(i)]));
    }
    return spec;
  });
}

}  // namespace slosh::campaign
