// One step of OperationalSpaceQpController, compiled (see _compiled_qp_step.py):
// pinocchio's terms at (q, v) (operational_space_qp_terms.cpp), the QP's
// assembly (a casadi-generated C function traced from the controller's own
// Python, passed in as a pointer) and the warm-started proxsuite dense solve,
// in one call.
//
// The input buffer is laid out as the traced function's: crba (n × n), h (n),
// J (6 × n), drift (6), q (n), v (n), then what the caller writes (the wrenches
// and parameters); the step fills the first four from q and v. All matrices in
// the buffers are row-major. Output buffer: [status, solve time (µs),
// iterations, finite (1 if the solution is), x (nz), τ (n) clipped to the effort
// limit (read from the inputs at `effort_offset`), J q̈ + J̇q̇ (6)]; status is
// proxsuite's QPSolverOutput, or -1 after an exception (its message in
// drakeloop_qp_step_error). drakeloop_qp_step_run returns 0 when the QP was
// solved and its solution is finite, 1 when not, -1 after an exception.

#include <proxsuite/proxqp/dense/dense.hpp>

#include <exception>
#include <string>
#include <vector>

#include "operational_space_qp_terms.hpp"

namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
// casadi's generated signature: int f(const double** arg, double** res,
// casadi_int* iw, double* w, int mem), casadi_int being long long
using Assemble = int (*)(const double**, double**, long long*, double*, int);

struct Step {
  void* robot;
  int n, nz, n_eq;
  Assemble assemble;
  std::vector<long long> iw;
  std::vector<double> w;
  double* inputs;
  const double* effort_limit;
  double* outputs;
  Eigen::MatrixXd H, A;
  RowMajor A_rows;
  Eigen::VectorXd g, b, l_box, u_box;
  proxsuite::proxqp::dense::QP<double> qp;
  bool solved_once = false;

  Step(const double* robot_description, const double* H_rows, int max_iterations,
       Assemble function, long long iw_size, long long w_size, double* inputs_,
       long long effort_offset, double* outputs_)
      : robot(drakeloop::MakeRobot(robot_description)),
        n(drakeloop::RobotDofs(robot)),
        nz(2 * n + 6),
        n_eq(n + 6),
        assemble(function),
        iw(iw_size),
        w(w_size),
        inputs(inputs_),
        effort_limit(inputs_ + effort_offset),
        outputs(outputs_),
        H(Eigen::Map<const RowMajor>(H_rows, nz, nz)),
        A_rows(n_eq, nz),
        g(nz),
        b(n_eq),
        l_box(nz),
        u_box(nz),
        qp(nz, n_eq, 0, true) {
    qp.settings.max_iter = max_iterations;
    qp.settings.compute_timings = true;
  }

  bool Run() {
    double* crba = inputs;
    double* h = crba + n * n;
    double* J = h + n;
    double* drift = J + 6 * n;
    const double* q = drift + 6;
    const double* v = q + n;
    drakeloop::RobotTerms(robot, q, v, crba, h, J, drift);

    const double* arguments[1] = {inputs};
    double* results[5] = {g.data(), A_rows.data(), b.data(), l_box.data(),
                          u_box.data()};
    assemble(arguments, results, iw.data(), w.data(), 0);
    A = A_rows;
    if (!solved_once) {
      qp.init(H, g, A, b, proxsuite::nullopt, proxsuite::nullopt, proxsuite::nullopt,
              l_box, u_box);
      qp.solve();
      // as the Python path: warm-starting before a first result crashes proxsuite 0.8
      qp.settings.initial_guess =
          proxsuite::proxqp::InitialGuessStatus::WARM_START_WITH_PREVIOUS_RESULT;
      solved_once = true;
    } else {  // H is constant
      qp.update(proxsuite::nullopt, g, A, b, proxsuite::nullopt, proxsuite::nullopt,
                proxsuite::nullopt, l_box, u_box);
      qp.solve();
    }
    const Eigen::VectorXd& x = qp.results.x;
    outputs[0] = static_cast<double>(qp.results.info.status);
    outputs[1] = qp.results.info.solve_time;
    outputs[2] = static_cast<double>(qp.results.info.iter);
    outputs[3] = x.allFinite() ? 1.0 : 0.0;
    Eigen::Map<Eigen::VectorXd>(outputs + 4, nz) = x;
    Eigen::Map<const Eigen::VectorXd> tau_max(effort_limit, n);
    Eigen::Map<Eigen::VectorXd>(outputs + 4 + nz, n) =
        x.segment(n, n).cwiseMax(-tau_max).cwiseMin(tau_max);
    Eigen::Map<Eigen::Matrix<double, 6, 1>> task_acceleration(outputs + 4 + nz + n);
    task_acceleration = Eigen::Map<const RowMajor>(J, 6, n) * x.head(n) +
                        Eigen::Map<const Eigen::Matrix<double, 6, 1>>(drift);
    return qp.results.info.status == proxsuite::proxqp::QPSolverOutput::PROXQP_SOLVED &&
           outputs[3] == 1.0;
  }
};

std::string last_error;

}  // namespace

extern "C" {

void* drakeloop_qp_step_create(const double* robot, const double* H, int max_iterations,
                               void* assemble, long long iw_size, long long w_size,
                               double* inputs, long long effort_offset,
                               double* outputs) {
  try {
    return new Step(robot, H, max_iterations,
                    reinterpret_cast<Assemble>(assemble), iw_size, w_size, inputs,
                    effort_offset, outputs);
  } catch (const std::exception& e) {
    last_error = e.what();
    return nullptr;
  }
}

int drakeloop_qp_step_run(void* step) {
  try {
    return static_cast<Step*>(step)->Run() ? 0 : 1;
  } catch (const std::exception& e) {
    last_error = e.what();
    static_cast<Step*>(step)->outputs[0] = -1.0;
    return -1;
  }
}

const char* drakeloop_qp_step_error() { return last_error.c_str(); }
}
