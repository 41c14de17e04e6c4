// SPDX-License-Identifier: MIT
// StateSpace: open loop, closed loop and the loop broken at the actuator, checked against
// finite differences, the closed loop's own AD Jacobian and the LQR gain; the exports.
#include <sys/resource.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "slosh/analysis/state_space.hpp"
#include "slosh/analysis/state_space_io.hpp"
#include "slosh/cvode.hpp"
#include "slosh/sample_models.hpp"
#include "support/instances/closed_loops.hpp"  // build-time device: shared instantiations

namespace slosh {
namespace {

double rel_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1e-300, b.norm());
}

// A and B of the two-mass vehicle against central differences of derivative() (an
// independent derivative), and the signal names and units.
TEST(StateSpace, OpenLoopMatchesCentralDifferences) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const Inputs<double> u0{0.01, 50.0};
  const StateSpace ss = open_loop_state_space(v, preset.x0, u0);
  ss.validate();
  EXPECT_EQ(ss.kind, "open loop");
  const Eigen::Index n = 8;
  Eigen::MatrixXd A(n, n), B(n, 2);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(preset.x0(j)));
    Eigen::VectorXd xp = preset.x0, xm = preset.x0;
    xp(j) += h;
    xm(j) -= h;
    A.col(j) = (v.derivative(xp, u0) - v.derivative(xm, u0)) / (2.0 * h);
  }
  for (int k = 0; k < 2; ++k) {
    const double h = k == 0 ? 1e-7 : 1e-3;
    Inputs<double> up = u0, um = u0;
    (k == 0 ? up.delta : up.M) += h;
    (k == 0 ? um.delta : um.M) -= h;
    B.col(k) = (v.derivative(preset.x0, up) - v.derivative(preset.x0, um)) / (2.0 * h);
  }
  EXPECT_LT(rel_diff(ss.A, A), 1e-7);
  EXPECT_LT(rel_diff(ss.B, B), 1e-7);
  EXPECT_TRUE(ss.C.isIdentity(0.0));
  EXPECT_TRUE(ss.D.isZero(0.0));
  EXPECT_EQ(ss.states[0].name, "v_x");
  EXPECT_EQ(ss.states[0].unit, "m/s");
  EXPECT_EQ(ss.states[2].unit, "rad");
  EXPECT_EQ(ss.states[3].unit, "rad/s");
  EXPECT_EQ(ss.states[4].name, "s_1");
  EXPECT_EQ(ss.states[4].unit, "m");
  EXPECT_EQ(ss.states[7].name, "s_2_dot");
  EXPECT_EQ(ss.states[7].unit, "m/s");
  EXPECT_EQ(ss.inputs[1].unit, "N m");
  EXPECT_EQ(state_unit("psi_1_dot"), "rad/s");
  EXPECT_EQ(state_unit("gimbal_angle"), "rad");
  EXPECT_EQ(state_unit("unknown"), "");
}

// The section 4.2.1 LQR on the pendulum vehicle: the closed loop's A is the closed loop's own
// AD Jacobian (ClosedLoop::jacobian, slosh::Dual), the broken loop's C is -K of the design over
// its states (zero elsewhere), and closing the broken loop gives the closed loop.
TEST(StateSpace, ClosedAndBrokenLoopsOfTheLqr) {
  const auto v = make_vehicle<1>(presets::pendulum_table_4_1().parameters);
  const LqrDesign d = samples::pendulum_lqr_design(v);
  const LqrPolicy policy(d);
  const Eigen::VectorXd x0 = presets::pendulum_table_4_1().x0;
  const StateSpace cl = closed_loop_state_space(v, policy, x0);
  const StateSpace br = loop_at_actuator_state_space(v, policy, x0);
  cl.validate();
  br.validate();
  const ClosedLoop loop(v, policy);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, 6);
  loop.jacobian(0.0, x0, J);
  EXPECT_LT(rel_diff(cl.A, J), 1e-12);
  EXPECT_LT(rel_diff(br.A + br.B * br.C, cl.A), 1e-14);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, 6);
  for (std::size_t k = 0; k < d.model.inputs.size(); ++k)
    for (std::size_t j = 0; j < d.model.states.size(); ++j)
      C(static_cast<Eigen::Index>(d.model.inputs[k]), d.model.states[j]) =
          -d.lqr.K(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j));
  EXPECT_LT(rel_diff(br.C, C), 1e-12);
  // Outputs of the closed loop: the states, then the applied inputs (C = [I; K], D = [0; I]).
  ASSERT_EQ(cl.outputs.size(), 8u);
  EXPECT_EQ(cl.outputs[6].name, "delta");
  EXPECT_EQ(cl.inputs[0].name, "delta_ext");
  EXPECT_EQ(br.inputs[1].name, "M_in");
  EXPECT_LT(rel_diff(cl.C.bottomRows(2), br.C), 1e-15);
  EXPECT_TRUE(cl.D.bottomRows(2).isIdentity(0.0));
  // The same law written for double states: its gain by central differences (h_j = 1e-6
  // max(1, |x_j|)) equals the AD one; the LQR is linear, so only rounding separates them.
  const auto double_only = [&policy](double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
    return Inputs<double>(policy(t, x));
  };
  const StateSpace fd = loop_at_actuator_state_space(v, double_only, x0);
  EXPECT_LT(rel_diff(fd.C, br.C), 1e-7);
}

// Numbers of the exports read back to the same doubles; the scripts build ss() objects; files
// are complete or absent.
TEST(StateSpace, ExportsRoundTripAndFilesAreAtomic) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const StateSpace ss = open_loop_state_space(v, preset.x0);
  const std::string json = to_json(ss);
  // Parse the "A" rows back: 8 x 8 numbers, each exactly the stored double.
  const auto at = json.find("\"A\": [[");
  ASSERT_NE(at, std::string::npos);
  const char* p = json.c_str() + at + 7;
  for (Eigen::Index i = 0; i < 8; ++i) {
    for (Eigen::Index j = 0; j < 8; ++j) {
      char* end = nullptr;
      const double value = std::strtod(p, &end);
      ASSERT_NE(end, p) << "entry (" << i << ", " << j << ")";
      EXPECT_EQ(value, ss.A(i, j)) << "entry (" << i << ", " << j << ")";
      p = end;
      while (*p == ',' || *p == ' ' || *p == ']' || *p == '[') ++p;
    }
  }
  EXPECT_NE(json.find("{\"name\": \"s_1\", \"unit\": \"m\"}"), std::string::npos);
  EXPECT_NE(json.find("\"kind\": \"open loop\""), std::string::npos);

  const std::string csv = to_csv(ss, 'B');
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "row,delta,M");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);
  EXPECT_THROW((void)to_csv(ss, 'E'), std::invalid_argument);
  EXPECT_NE(to_matlab(ss).find("sys = ss(A, B, C, D, 'StateName', state_names"), std::string::npos);
  EXPECT_NE(to_python(ss).find("sys = control.ss(A, B, C, D, states=states"), std::string::npos);

  const auto dir = std::filesystem::temp_directory_path() / "slosh_state_space_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  write_state_space(ss, dir / "two_mass");
  for (const char* f :
       {"two_mass.json", "two_mass_A.csv", "two_mass_D.csv", "two_mass.m", "two_mass.py"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::ifstream in(dir / "two_mass.json");
  std::stringstream back;
  back << in.rdbuf();
  EXPECT_EQ(back.str(), json);
  // A stem whose .m file MATLAB/Octave could not run by name (a dot, a leading digit, a dash)
  // is refused before any file is written.
  for (const char* bad : {"loop_pd_w0.5", "2mass", "two-mass", ""}) {
    try {
      write_state_space(ss, dir / bad);
      ADD_FAILURE() << "no exception for '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("MATLAB/Octave and Python name"), std::string::npos);
    }
  }
  // Into a directory that does not exist: an error naming the file, and nothing left behind.
  try {
    write_state_space(ss, dir / "missing" / "x");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("x.json"), std::string::npos) << e.what();
  }
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(e.path().extension().string().find("tmp"), std::string::npos) << e.path();
  }
  EXPECT_EQ(files, 7);
  std::filesystem::remove_all(dir);

  StateSpace bad = ss;
  bad.B.resize(8, 3);
  bad.B.setZero();
  try {
    bad.validate();
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("StateSpace.B is 8 x 3, must be 8 x 2"), std::string::npos)
        << e.what();
  }
  bad = ss;
  bad.A(1, 2) = std::nan("");
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// A write that fails part-way (a file size limit the .json fits under and the _A.csv does not)
// leaves the previous export of the stem complete and untouched, and no temporary (issue #26).
// Before: the new .json stood beside the old _A.csv ... .py.
TEST(StateSpaceDeathTest, AnExportFailingPartWayLeavesThePreviousOne) {
  namespace fs = std::filesystem;
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const StateSpace previous = open_loop_state_space(v, preset.x0);
  StateSpace big = previous;  // long state names: twice per row and column in _A.csv
  for (Signal& st : big.states) st.name = std::string(3000, 'x') + st.name;
  const std::size_t json_size = to_json(big).size(), a_size = to_csv(big, 'A').size();
  ASSERT_LT(json_size + 1000, a_size);
  const auto dir = fs::temp_directory_path() / "slosh_state_space_partial_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_state_space(previous, dir / "plant");
  const auto snapshot = [&dir] {
    std::map<std::string, std::string> files;  // name -> size and hash of the contents
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      std::ifstream in(e.path(), std::ios::binary);
      files[fs::relative(e.path(), dir).string()] =
          e.is_directory() ? "<dir>" : std::string(std::istreambuf_iterator<char>(in), {});
    }
    return files;
  };
  const auto before = snapshot();
  ASSERT_EQ(before.size(), 7U);
  const rlim_t limit = static_cast<rlim_t>((json_size + a_size) / 2);
  EXPECT_EXIT(
      {
        std::signal(SIGXFSZ, SIG_IGN);  // the write fails with EFBIG instead
        rlimit rl;
        rl.rlim_cur = rl.rlim_max = limit;
        setrlimit(RLIMIT_FSIZE, &rl);
        try {
          write_state_space(big, dir / "plant");
        } catch (const std::runtime_error&) {
          std::_Exit(3);
        }
        std::_Exit(0);
      },
      testing::ExitedWithCode(3), "");
  EXPECT_EQ(snapshot(), before);  // the same seven files, byte for byte, and nothing else
  fs::remove_all(dir);
}

}  // namespace
}  // namespace slosh
