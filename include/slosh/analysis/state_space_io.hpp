// SPDX-License-Identifier: MIT
// StateSpace out: JSON, CSV, and MATLAB/Octave and Python scripts that rebuild the model.
#pragma once

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <Eigen/Core>

#include "slosh/analysis/state_space.hpp"
#include "slosh/core/files.hpp"

namespace slosh {

namespace detail {
/// s += a + b + ... without temporaries (and without GCC 12's false -Wrestrict on
/// `"literal" + std::string`).
template <class... T>
void append(std::string& s, const T&... parts) {
  (s.append(std::string_view(parts)), ...);
}

/// Shortest decimal that reads back to the same double (std::to_chars); "NaN"/"Infinity" never
/// occur: StateSpace::validate() runs first.
inline std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

inline std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// Rows of M as "[[a, b], [c, d]]" (JSON, Python) or "[a, b; c, d]" (MATLAB).
inline std::string matrix_literal(const Eigen::MatrixXd& M, bool matlab) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    if (!matlab) s += (i ? ", [" : "[");
    for (Eigen::Index j = 0; j < M.cols(); ++j) {
      if (j) s += matlab ? " " : ", ";
      s += shortest(M(i, j));
    }
    if (matlab) {
      if (i + 1 < M.rows()) s += "; ";
    } else {
      s += "]";
    }
  }
  return s + "]";
}

inline std::string vector_literal(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    s += shortest(v(i));
  }
  return s + "]";
}

inline std::string names_literal(const std::vector<Signal>& v, bool matlab) {
  std::string s = matlab ? "{" : "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    if (matlab) {
      append(s, "'", v[i].name, "'");
    } else {
      s += quoted(v[i].name);
    }
  }
  return s + (matlab ? "}" : "]");
}

/// Former name of slosh::write_file_atomically() (slosh/core/files.hpp).
inline void write_atomically(const std::filesystem::path& path, const std::string& text) {
  write_file_atomically(path, text);
}
}  // namespace detail

/// The model as JSON: {"kind", "t0", "x0", "u0" ({"delta", "M"}, or StateSpace::u0_named), "A",
/// "B", "C", "D" (arrays of rows), "states", "inputs", "outputs" (arrays of {"name", "unit"})}.
/// Numbers in the shortest form that reads back to the same double.
inline std::string to_json(const StateSpace& ss) {
  ss.validate();
  auto signals = [](const std::vector<Signal>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i) s += ", ";
      detail::append(s, "{\"name\": ", detail::quoted(v[i].name),
                     ", \"unit\": ", detail::quoted(v[i].unit), "}");
    }
    return s + "]";
  };
  std::string s = "{\n";
  detail::append(s, "  \"kind\": ", detail::quoted(ss.kind), ",\n");
  detail::append(s, "  \"t0\": ", detail::shortest(ss.t0), ",\n");
  detail::append(s, "  \"x0\": ", detail::vector_literal(ss.x0), ",\n");
  if (ss.u0_named.empty()) {
    detail::append(s, "  \"u0\": {\"delta\": ", detail::shortest(ss.u0.delta),
                   ", \"M\": ", detail::shortest(ss.u0.M), "},\n");
  } else {
    s += "  \"u0\": {";
    for (std::size_t i = 0; i < ss.u0_named.size(); ++i)
      detail::append(s, i ? ", " : "", detail::quoted(ss.u0_named[i].first), ": ",
                     detail::shortest(ss.u0_named[i].second));
    s += "},\n";
  }
  detail::append(s, "  \"A\": ", detail::matrix_literal(ss.A, false), ",\n");
  detail::append(s, "  \"B\": ", detail::matrix_literal(ss.B, false), ",\n");
  detail::append(s, "  \"C\": ", detail::matrix_literal(ss.C, false), ",\n");
  detail::append(s, "  \"D\": ", detail::matrix_literal(ss.D, false), ",\n");
  detail::append(s, "  \"states\": ", signals(ss.states), ",\n");
  detail::append(s, "  \"inputs\": ", signals(ss.inputs), ",\n");
  detail::append(s, "  \"outputs\": ", signals(ss.outputs), "\n}\n");
  return s;
}

/// One matrix as CSV: a header row "row,<column names>", then one row per matrix row led by
/// its name. `which` is 'A', 'B', 'C' or 'D'.
inline std::string to_csv(const StateSpace& ss, char which) {
  ss.validate();
  const Eigen::MatrixXd* M = nullptr;
  const std::vector<Signal>*rows = nullptr, *cols = nullptr;
  switch (which) {
    case 'A':
      M = &ss.A, rows = &ss.states, cols = &ss.states;
      break;
    case 'B':
      M = &ss.B, rows = &ss.states, cols = &ss.inputs;
      break;
    case 'C':
      M = &ss.C, rows = &ss.outputs, cols = &ss.states;
      break;
    case 'D':
      M = &ss.D, rows = &ss.outputs, cols = &ss.inputs;
      break;
    default:
      throw std::invalid_argument(std::string("to_csv: matrix '") + which +
                                  "' must be 'A', 'B', 'C' or 'D'");
  }
  std::string s = "row";
  for (const Signal& c : *cols) detail::append(s, ",", c.name);
  s += "\n";
  for (Eigen::Index i = 0; i < M->rows(); ++i) {
    s += (*rows)[static_cast<std::size_t>(i)].name;
    for (Eigen::Index j = 0; j < M->cols(); ++j)
      detail::append(s, ",", detail::shortest((*M)(i, j)));
    s += "\n";
  }
  return s;
}

/// A MATLAB/Octave script that rebuilds the model: A, B, C, D and, where the Control System
/// Toolbox (MATLAB) or the control package (Octave) provides `ss`, `sys` with the signal
/// names.
inline std::string to_matlab(const StateSpace& ss) {
  ss.validate();
  std::string s;
  detail::append(s, "% slosh StateSpace: ", ss.kind, " at t0 = ", detail::shortest(ss.t0),
                 " s (SI units)\n");
  detail::append(s, "A = ", detail::matrix_literal(ss.A, true), ";\n");
  detail::append(s, "B = ", detail::matrix_literal(ss.B, true), ";\n");
  detail::append(s, "C = ", detail::matrix_literal(ss.C, true), ";\n");
  detail::append(s, "D = ", detail::matrix_literal(ss.D, true), ";\n");
  detail::append(s, "state_names = ", detail::names_literal(ss.states, true), ";\n");
  detail::append(s, "input_names = ", detail::names_literal(ss.inputs, true), ";\n");
  detail::append(s, "output_names = ", detail::names_literal(ss.outputs, true), ";\n");
  s += "if exist('ss')\n  sys = ss(A, B, C, D, 'StateName', state_names, 'InputName', "
       "input_names, 'OutputName', output_names);\nend\n";
  return s;
}

/// A Python script that rebuilds the model as numpy arrays and, when python-control is
/// installed, `sys = control.ss(A, B, C, D, ...)` with the signal names.
inline std::string to_python(const StateSpace& ss) {
  ss.validate();
  std::string s;
  detail::append(s, "# slosh StateSpace: ", ss.kind, " at t0 = ", detail::shortest(ss.t0),
                 " s (SI units)\nimport numpy as np\n\n");
  detail::append(s, "A = np.array(", detail::matrix_literal(ss.A, false), ")\n");
  detail::append(s, "B = np.array(", detail::matrix_literal(ss.B, false), ")\n");
  detail::append(s, "C = np.array(", detail::matrix_literal(ss.C, false), ")\n");
  detail::append(s, "D = np.array(", detail::matrix_literal(ss.D, false), ")\n");
  detail::append(s, "states = ", detail::names_literal(ss.states, false), "\n");
  detail::append(s, "inputs = ", detail::names_literal(ss.inputs, false), "\n");
  detail::append(s, "outputs = ", detail::names_literal(ss.outputs, false), "\n");
  s += "try:\n    import control\n    sys = control.ss(A, B, C, D, states=states, "
       "inputs=inputs, outputs=outputs)\nexcept ImportError:\n    sys = None\n";
  return s;
}

/// Writes the model: `<stem>.json`, `<stem>_A.csv` ... `<stem>_D.csv`, `<stem>.m` and
/// `<stem>.py`, as one set (slosh::OutputSet): the seven files are written into a staging
/// folder beside them and moved into place together, so a failed write (disk full) leaves the
/// previous export of that stem complete and untouched, and no temporary. The folder of `stem`
/// must exist. The file name of `stem` must be a MATLAB/Octave and Python name (a letter, then
/// letters, digits or underscores; at most 63 characters), so that `<stem>.m` can be run and
/// `<stem>.py` imported by name.
/// @throws std::invalid_argument for a stem that is no such name, before writing anything;
///         std::runtime_error naming the file when writing fails.
inline void write_state_space(const StateSpace& ss, const std::filesystem::path& stem) {
  const std::string name = stem.filename().string();
  const bool identifier = !name.empty() && name.size() <= 63 &&
                          std::isalpha(static_cast<unsigned char>(name.front())) &&
                          std::all_of(name.begin(), name.end(), [](char c) {
                            return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
                          });
  if (!identifier) {
    throw std::invalid_argument(
        "write_state_space: stem file name '" + name +
        "': must be a MATLAB/Octave and Python name (a letter, then letters, digits or "
        "underscores; at most 63 characters), so that the .m file runs and the .py file "
        "imports by name (e.g. 'loop_pd_w0p5' for 'loop_pd_w0.5')");
  }
  ss.validate();
  const std::filesystem::path dir = stem.has_parent_path() ? stem.parent_path() : ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw std::runtime_error("cannot write " + stem.string() +
                             ".json: no such directory: " + dir.string());
  const std::vector<std::string> files = {name + ".json",  name + "_A.csv", name + "_B.csv",
                                          name + "_C.csv", name + "_D.csv", name + ".m",
                                          name + ".py"};
  OutputSet set(dir, name + ".state_space", files);
  set.write(files[0], to_json(ss));
  for (int k = 0; k < 4; ++k) set.write(files[1 + k], to_csv(ss, "ABCD"[k]));
  set.write(files[5], to_matlab(ss));
  set.write(files[6], to_python(ss));
  set.commit();
}

}  // namespace slosh
