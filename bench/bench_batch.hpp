#pragma once
/// \file bench_batch.hpp
/// ccr_bench's batch cases, per configuration: batch_fk and batch_fk_jac (ccr::BatchEvaluator,
/// batch/batch.hpp: tip position and rotation, and the tip position Jacobian, on
/// cfg.threads threads, in the kernels' variant cfg.isa) beside loop_fk and loop_fk_jac,
/// the one-at-a-time loop of forward_kinematics (and tip_position_jacobian) writing the same
/// outputs into the same caller-owned buffers. Each call evaluates kBatchSize
/// configurations (the fixture's 64, repeated); timings and instruction counts are divided
/// by it.

#include <ccr/batch/batch.hpp>

#include <string>
#include <vector>

#include "bench_support.hpp"

namespace ccr_bench {

/// Configurations per timed call of a batch case.
inline constexpr long kBatchSize = 4096;

/// Runs or times one batch case for a fixture; false if name is not one.
template <typename S, int N, typename RunOrTime>
bool run_batch_case(const std::string& name, const Fixture<S, N>& fx, const Config& cfg, RunOrTime&& run_or_time,
                    Result& out) {
  const bool batch = name == "batch_fk" || name == "batch_fk_jac";
  const bool loop = name == "loop_fk" || name == "loop_fk_jac";
  if (!batch && !loop) return false;
  const bool jac = name == "batch_fk_jac" || name == "loop_fk_jac";
  const ccr::Model<S, N>& m = fx.model;
  const int dof = m.dof();
  const long K = kBatchSize;
  std::vector<S> Q(static_cast<std::size_t>(K * dof));
  for (long k = 0; k < K; ++k)
    for (int c = 0; c < dof; ++c) Q[std::size_t(k * dof + c)] = fx.configs[std::size_t(k) % fx.configs.size()][c];
  // Caller-owned outputs, touched before the first call.
  std::vector<S> positions(std::size_t(3 * K), S(0)), rotations(std::size_t(9 * K), S(0)),
      J(jac ? std::size_t(3 * dof * K) : 0, S(0));
  std::vector<ccr::Status> status(std::size_t(K), ccr::Status::ok);
  ccr::BatchOutput<S> outputs;
  outputs.positions = positions.data();
  outputs.rotations = rotations.data();
  outputs.position_jacobians = jac ? J.data() : nullptr;
  outputs.status = status.data();
  const ccr::BatchIsa isa = cfg.isa == "baseline" ? ccr::BatchIsa::baseline
                           : cfg.isa == "avx2"   ? ccr::BatchIsa::avx2
                                                 : ccr::BatchIsa::automatic;
  ccr::BatchEvaluator<S, N> evaluator(m, batch ? std::max(1, cfg.threads) : 1, isa);
  ccr::KinematicsData<S, N> kin(m);
  using RowMajor = Eigen::Matrix<S, 3, Eigen::Dynamic, Eigen::RowMajor>;
  auto call = [&](long) {
    if (batch) {
      evaluator.evaluate(Q.data(), K, outputs);
    } else {
      for (long k = 0; k < K; ++k) {
        const Eigen::Map<const ccr::VecX<S>> q(Q.data() + k * dof, dof);
        status[std::size_t(k)] = ccr::forward_kinematics(m, kin, q);
        Eigen::Map<ccr::Vec3<S>>(positions.data() + 3 * k) = kin.op_tip;
        Eigen::Map<Eigen::Matrix<S, 3, 3, Eigen::RowMajor>>(rotations.data() + 9 * k) = kin.oR_tip;
        if (jac) {
          Eigen::Map<RowMajor> Jk(J.data() + 3 * dof * k, 3, dof);
          ccr::tip_position_jacobian(m, kin, Jk);
        }
      }
    }
    keep(positions);
    keep(J);
  };
  const bool ok = run_or_time(call, std::max(10, cfg.samples / 20));
  for (double* v : {&out.mean_ns, &out.p50_ns, &out.p99_ns, &out.max_ns}) *v /= double(K);
  out.batch = static_cast<int>(K);
  return ok;
}

}  // namespace ccr_bench
