// SPDX-License-Identifier: MIT
// Checker for the example tests: reads a CSV written by a reproduction program and checks
// predicates.
//
// Usage: example_check FILE [options]; every predicate that fails is printed and the exit status
// is 1 (0 when all hold, 2 for a bad command line or an unreadable file). Predicates:
//   --columns a,b,c        the header is exactly this
//   --min-rows N           at least N data rows
//   --where COL=TEXT       keep only rows whose COL equals TEXT (e.g. a run of a summary file)
//   --max-abs COL[@T]=V    |COL| <= V on every row (with t >= T when @T is given)
//   --peak-min COL=V       max |COL| >= V
//   --max COL[@T]=V        COL <= V on every row;  --min COL[@T]=V  COL >= V on every row
//   --final-abs COL=V      |COL| <= V on the last row
//   --final-min-abs COL=V  |COL| >= V on the last row
//   --final-near COL=V:TOL |COL - V| <= TOL on the last row
//   --key-near KEY=V:TOL   for key,value files: |value(KEY) - V| <= TOL
//   --key-max KEY=V, --key-min KEY=V
// A NaN where a predicate looks fails it.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  long column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<long>(i);
    return -1;
  }
};

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, sep)) out.push_back(f);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

double to_number(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return (end == s.c_str() || *end != '\0') ? std::nan("") : v;
}

// "COL[@T]=V[:TOL]" -> parts.
struct Spec {
  std::string col;
  double from = -std::numeric_limits<double>::infinity();
  double value = 0, tol = 0;
  std::string text;
};

bool parse_spec(const std::string& s, Spec& out, bool with_tol) {
  const auto eq = s.find('=');
  if (eq == std::string::npos) return false;
  std::string lhs = s.substr(0, eq), rhs = s.substr(eq + 1);
  out.text = s;
  if (const auto at = lhs.find('@'); at != std::string::npos) {
    out.from = to_number(lhs.substr(at + 1));
    lhs = lhs.substr(0, at);
    if (std::isnan(out.from)) return false;
  }
  out.col = lhs;
  if (with_tol) {
    const auto colon = rhs.find(':');
    if (colon == std::string::npos) return false;
    out.tol = to_number(rhs.substr(colon + 1));
    rhs = rhs.substr(0, colon);
    if (std::isnan(out.tol)) return false;
  }
  out.value = to_number(rhs);
  return !std::isnan(out.value);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Checks a CSV file written by a slosh reproduction program (see the header of "
      "example_check.cpp)."};
  std::string file, columns, where;
  std::size_t min_rows = 0;
  std::vector<std::string> max_abs, peak_min, max_v, min_v, final_abs, final_min_abs, final_near,
      key_near, key_max, key_min;
  app.add_option("file", file, "CSV file")->required();
  app.add_option("--columns", columns, "expected header, comma separated");
  app.add_option("--min-rows", min_rows, "minimum number of data rows");
  app.add_option("--where", where, "COL=TEXT row filter");
  app.add_option("--max-abs", max_abs, "COL[@T]=V");
  app.add_option("--peak-min", peak_min, "COL=V");
  app.add_option("--max", max_v, "COL[@T]=V");
  app.add_option("--min", min_v, "COL[@T]=V");
  app.add_option("--final-abs", final_abs, "COL=V");
  app.add_option("--final-min-abs", final_min_abs, "COL=V");
  app.add_option("--final-near", final_near, "COL=V:TOL");
  app.add_option("--key-near", key_near, "KEY=V:TOL");
  app.add_option("--key-max", key_max, "KEY=V");
  app.add_option("--key-min", key_min, "KEY=V");
  CLI11_PARSE(app, argc, argv);

  std::ifstream in(file);
  if (!in) {
    std::cerr << "example_check: cannot read " << file << "\n";
    return 2;
  }
  Table t;
  std::string line;
  if (!std::getline(in, line)) {
    std::cerr << "example_check: " << file << " is empty\n";
    return 2;
  }
  t.header = split(line, ',');
  while (std::getline(in, line))
    if (!line.empty()) t.rows.push_back(split(line, ','));

  int failures = 0;
  auto fail = [&](const std::string& what) {
    std::cout << "FAIL " << file << ": " << what << "\n";
    ++failures;
  };
  auto ok = [&](const std::string& what) { std::cout << "ok   " << what << "\n"; };

  if (!columns.empty()) {
    std::string got;
    for (std::size_t i = 0; i < t.header.size(); ++i) got += (i ? "," : "") + t.header[i];
    if (got != columns) {
      fail("header is\n  " + got + "\nexpected\n  " + columns);
    } else {
      ok("header");
    }
  }
  if (!where.empty()) {
    const auto eq = where.find('=');
    const long c = eq == std::string::npos ? -1 : t.column(where.substr(0, eq));
    if (c < 0) {
      std::cerr << "example_check: bad --where " << where << "\n";
      return 2;
    }
    std::vector<std::vector<std::string>> kept;
    for (auto& r : t.rows)
      if (static_cast<std::size_t>(c) < r.size() &&
          r[static_cast<std::size_t>(c)] == where.substr(eq + 1))
        kept.push_back(r);
    t.rows = std::move(kept);
  }
  for (const auto& r : t.rows) {
    if (r.size() != t.header.size()) {
      fail("a row has " + std::to_string(r.size()) + " fields, the header " +
           std::to_string(t.header.size()));
      break;
    }
  }
  if (t.rows.size() < min_rows)
    fail(std::to_string(t.rows.size()) + " rows < " + std::to_string(min_rows));
  if (t.rows.empty()) {
    fail("no data rows");
    return 1;
  }
  const long tcol = t.column("t");
  auto value = [&](std::size_t row, long col) {
    return to_number(t.rows[row][static_cast<std::size_t>(col)]);
  };
  auto column_of = [&](const Spec& s) {
    const long c = t.column(s.col);
    if (c < 0) fail("no column '" + s.col + "' (" + s.text + ")");
    return c;
  };

  // Row-wise predicates: kind 0 |x| <= v, 1 x <= v, 2 x >= v.
  auto rowwise = [&](const std::vector<std::string>& specs, int kind, const char* name) {
    for (const auto& text : specs) {
      Spec s;
      if (!parse_spec(text, s, false)) {
        fail(std::string("bad ") + name + " " + text);
        continue;
      }
      const long c = column_of(s);
      if (c < 0) continue;
      if (s.from > -1e308 && tcol < 0) {
        fail("@T needs a t column: " + text);
        continue;
      }
      bool good = true;
      for (std::size_t k = 0; k < t.rows.size() && good; ++k) {
        if (s.from > -1e308 && value(k, tcol) < s.from) continue;
        const double v = value(k, c);
        const bool holds = kind == 0   ? std::abs(v) <= s.value
                           : kind == 1 ? v <= s.value
                                       : v >= s.value;
        if (!holds) {
          std::ostringstream os;
          os.precision(10);
          os << name << " " << text << ": row " << k + 1
             << (tcol >= 0 ? " (t = " + t.rows[k][static_cast<std::size_t>(tcol)] + ")" : "")
             << " has " << s.col << " = " << v;
          fail(os.str());
          good = false;
        }
      }
      if (good) ok(std::string(name) + " " + text);
    }
  };
  rowwise(max_abs, 0, "--max-abs");
  rowwise(max_v, 1, "--max");
  rowwise(min_v, 2, "--min");

  for (const auto& text : peak_min) {
    Spec s;
    if (!parse_spec(text, s, false)) {
      fail("bad --peak-min " + text);
      continue;
    }
    const long c = column_of(s);
    if (c < 0) continue;
    double peak = 0.0;
    for (std::size_t k = 0; k < t.rows.size(); ++k) peak = std::max(peak, std::abs(value(k, c)));
    if (peak >= s.value) {
      ok("--peak-min " + text);
    } else {
      fail("--peak-min " + text + ": max |" + s.col + "| = " + std::to_string(peak));
    }
  }
  auto last = [&](long c) { return value(t.rows.size() - 1, c); };
  for (const auto& text : final_abs) {
    Spec s;
    if (!parse_spec(text, s, false)) {
      fail("bad --final-abs " + text);
      continue;
    }
    const long c = column_of(s);
    if (c < 0) continue;
    const double v = last(c);
    if (std::abs(v) <= s.value) {
      ok("--final-abs " + text);
    } else {
      fail("--final-abs " + text + ": last " + s.col + " = " + std::to_string(v));
    }
  }
  for (const auto& text : final_min_abs) {
    Spec s;
    if (!parse_spec(text, s, false)) {
      fail("bad --final-min-abs " + text);
      continue;
    }
    const long c = column_of(s);
    if (c < 0) continue;
    const double v = last(c);
    if (std::abs(v) >= s.value) {
      ok("--final-min-abs " + text);
    } else {
      fail("--final-min-abs " + text + ": last " + s.col + " = " + std::to_string(v));
    }
  }
  for (const auto& text : final_near) {
    Spec s;
    if (!parse_spec(text, s, true)) {
      fail("bad --final-near " + text);
      continue;
    }
    const long c = column_of(s);
    if (c < 0) continue;
    const double v = last(c);
    if (std::abs(v - s.value) <= s.tol) {
      ok("--final-near " + text);
    } else {
      fail("--final-near " + text + ": last " + s.col + " = " + std::to_string(v));
    }
  }

  // key,value files
  std::map<std::string, double> kv;
  if (t.header.size() == 2 && t.header[0] == "key")
    for (const auto& r : t.rows) kv[r[0]] = to_number(r[1]);
  auto key_checks = [&](const std::vector<std::string>& specs, int kind, const char* name) {
    for (const auto& text : specs) {
      Spec s;
      if (!parse_spec(text, s, kind == 0)) {
        fail(std::string("bad ") + name + " " + text);
        continue;
      }
      const auto it = kv.find(s.col);
      if (it == kv.end()) {
        fail(std::string(name) + " " + text + ": no key " + s.col);
        continue;
      }
      const double v = it->second;
      const bool holds = kind == 0   ? std::abs(v - s.value) <= s.tol
                         : kind == 1 ? v <= s.value
                                     : v >= s.value;
      if (holds) {
        ok(std::string(name) + " " + text);
      } else {
        std::ostringstream os;
        os.precision(10);
        os << name << " " << text << ": " << s.col << " = " << v;
        fail(os.str());
      }
    }
  };
  key_checks(key_near, 0, "--key-near");
  key_checks(key_max, 1, "--key-max");
  key_checks(key_min, 2, "--key-min");

  if (failures == 0) std::cout << "example_check: all checks hold for " << file << "\n";
  return failures == 0 ? 0 : 1;
}
