// pinocchio's RNEA over many samples in one call (see compiled_rnea.py).

#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

#include <exception>
#include <string>

#include "pinocchio_model.hpp"

namespace {

struct Batch {
  pinocchio::Model model;
  pinocchio::Data data;
  // pinocchio's argument types exactly, so that its library's instantiation serves
  Eigen::VectorXd q, v, a;

  explicit Batch(const double* description)
      : model(drakeloop::ModelFromDescription(description)),
        data(model),
        q(model.nv),
        v(model.nv),
        a(model.nv) {}
};

std::string last_error;

}  // namespace

extern "C" {

void* drakeloop_rnea_create(const double* description) {
  try {
    return new Batch(description);
  } catch (const std::exception& e) {
    last_error = e.what();
    return nullptr;
  }
}

// τ = RNEA(q, v, a) of `rows` samples, each argument and τ row-major (rows × nv).
void drakeloop_rnea_run(void* batch_, long long rows, const double* q, const double* v,
                        const double* a, double* tau) {
  Batch& batch = *static_cast<Batch*>(batch_);
  const int n = batch.model.nv;
  const Eigen::Ref<const Eigen::VectorXd> Q(batch.q), V(batch.v), A(batch.a);
  for (long long i = 0; i < rows; ++i) {
    batch.q = Eigen::Map<const Eigen::VectorXd>(q + i * n, n);
    batch.v = Eigen::Map<const Eigen::VectorXd>(v + i * n, n);
    batch.a = Eigen::Map<const Eigen::VectorXd>(a + i * n, n);
    Eigen::Map<Eigen::VectorXd>(tau + i * n, n) =
        pinocchio::rnea(batch.model, batch.data, Q, V, A);
  }
}

const char* drakeloop_rnea_error() { return last_error.c_str(); }
}
