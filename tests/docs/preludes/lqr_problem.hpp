// Prelude `lqr_problem` (tests/docs/extract_snippets.cmake): `A`, `B`, `Q`, `R` of an LQR
// problem: a double integrator (x = [angle, rate], u = torque), unit weights.
#include <Eigen/Core>

const Eigen::MatrixXd A = (Eigen::MatrixXd(2, 2) << 0.0, 1.0, 0.0, 0.0).finished();
const Eigen::MatrixXd B = (Eigen::MatrixXd(2, 1) << 0.0, 1.0).finished();
const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(1, 1);
