// The batch kernels (ccr/batch/batch.hpp) against the single-configuration calls they are
// made of: forward kinematics, tip Jacobians and cable lengths of K configurations, every
// chart, a mixed robot with spacers, a tool offset and a base transform; bad configurations
// (NaN, s <= 0, kappa = 0) get the single call's status and leave their neighbours alone;
// K not a multiple of the packet width; 1, 2 and 3 threads, of an evaluator's own pool or of one
// shared pool (each chunk once, on the threads asked for); any subset of the outputs (the
// tip frame alone takes a path that keeps less of the chain), fixed and Dynamic sizes; each in
// the build's own variant and the AVX2 one, which gives the same bits. And the lanes' sincos
// against the scalar one.

#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <thread>
#include <random>
#include <vector>

#include "ccr/batch/batch.hpp"
#include "ccr/ccr.hpp"
#include "support/batch_buffers.hpp"
#include "support/build_model.hpp"
#include "support/test_seed.hpp"

namespace {

using ccr::Chart;
using Model = ccr::Model<double, ccr::Dynamic>;

/// Sections of 0.3, 0.25, 0.35 (and 0.2) m of the given kinds, three cables on each, a
/// turned and shifted base, planar planes at 0.4 and -1.1 rad, optional spacers after
/// sections 1 and 2 and a tool offset.
ccr::RobotSpec<double> robot(const std::vector<Chart>& kinds, ccr::AngleConvention angles, bool spacers,
                             bool tool) {
  ccr::RobotSpec<double> spec;
  const double lengths[] = {0.3, 0.25, 0.35, 0.2};
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    spec.lengths.push_back(lengths[i]);
    const bool planar = kinds[i] == Chart::planar || kinds[i] == Chart::planar_extensible;
    spec.plane_angles.push_back(!planar ? 0.0 : (i % 2 == 0 ? 0.4 : -1.1));
    for (int k = 0; k < 3; ++k) spec.cables.push_back({int(i) + 1, 0.006 + 0.002 * double(i), 2.1 * k + 0.2 * double(i)});
  }
  spec.chart = kinds[0];
  spec.section_charts = kinds;
  spec.angles = angles;
  if (spacers) spec.spacers = {{1, 0.04}, {2, 0.02}};
  if (tool) {
    spec.tool_offset = Eigen::Vector3d(0.01, 0.0, 0.02);
    spec.tool_rotation = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()).toRotationMatrix();
  }
  spec.base_position = Eigen::Vector3d(0.02, -0.01, 0.05);
  spec.base_rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, -2, 2).normalized()).toRotationMatrix();
  return spec;
}

/// K random configurations (rows of a K x m row-major array), each section's from random
/// natural coordinates: bend up to 1.2 rad (down to 1e-9 in one row in ten, to reach the
/// series branches), any direction, arc length 0.7 to 1.4 L0.
std::vector<double> configurations(const Model& model, long K, std::mt19937& rng) {
  std::uniform_real_distribution<double> bend(-1.2, 1.2), turn(-3.1, 3.1), stretch(0.7, 1.4);
  const int m = model.dof();
  std::vector<double> Q(static_cast<std::size_t>(K * m));
  for (long k = 0; k < K; ++k)
    ccr::for_each_section(model, [&](int i, auto kind) {
      using K_ = decltype(kind);
      const double b = k % 10 == 3 ? 1e-9 : bend(rng), th = turn(rng);
      K_::from_natural(stretch(rng) * model.lengths[i], b * std::cos(th), b * std::sin(th), th,
                       Q.data() + k * m + model.offset(i));
    });
  return Q;
}

/// Every output of a batch, in vectors it owns.
using Outputs = ccr_test::BatchBuffers<double>;

/// Checks row k of a batch against the single calls at that configuration: status equal,
/// and for a valid one every value within 1e-15 of the robot's length scale (rotations: of 1).
void check_row(const Model& model, const double* q, const Outputs& o, long k, double scale) {
  const int m = model.dof(), c = model.cable_count;
  ccr::KinematicsData<double, ccr::Dynamic> kin(model);
  ccr::CableData<double, ccr::Dynamic> cd(model);
  ccr::TipJacobian<double, ccr::Dynamic> J_x(3, m), J_w(3, m);
  const Eigen::Map<const Eigen::VectorXd> qk(q, m);
  ccr::Status status = ccr::forward_kinematics(model, kin, qk);
  if (status != ccr::Status::invalid_input) {
    ccr::tip_jacobians(model, kin, J_x, J_w);
    status = ccr::worst(status, ccr::cable_lengths(model, kin, cd));
  }
  INFO("row " << k);
  REQUIRE(o.status[k] == status);
  if (status == ccr::Status::invalid_input) {
    CHECK(std::isnan(o.positions[3 * k]));
    CHECK(std::isnan(o.J_x[3 * m * k]));
    return;
  }
  const double tol = 1e-15 * scale;
  for (int a = 0; a < 3; ++a) CHECK(std::abs(o.positions[3 * k + a] - kin.op_tip[a]) <= tol);
  for (int a = 0; a < 9; ++a) CHECK(std::abs(o.rotations[9 * k + a] - kin.oR_tip(a / 3, a % 3)) <= 1e-15);
  for (int a = 0; a < 3 * m; ++a) {
    const double jx = J_x(a / m, a % m), jw = J_w(a / m, a % m);
    CHECK(std::abs(o.J_x[3 * m * k + a] - jx) <= tol * std::max(1.0, std::abs(jx)));
    CHECK(std::abs(o.J_w[3 * m * k + a] - jw) <= 1e-15 * std::max(1.0, std::abs(jw)));
  }
  for (int j = 0; j < c; ++j) {
    CHECK(std::abs(o.lengths[c * k + j] - cd.length[j]) <= tol);
    CHECK(std::abs(o.deltas[c * k + j] - cd.delta[j]) <= tol);
    CHECK(std::abs(o.bends[c * k + j] - cd.delta_bend[j]) <= tol);
  }
}

/// The kernels' variants to test: the build's own and the AVX2 one (which is the build's
/// own again where this build or processor has no AVX2 variant: batch/isa.hpp).
const ccr::BatchIsa kIsas[] = {ccr::BatchIsa::baseline, ccr::BatchIsa::avx2};

/// The robot's length scale [m]: its longest reach, every section at 1.4 L0, the spacers and the tool.
double length_scale(const Model& model) {
  return 1.4 * model.lengths.sum() + model.spacer_after.sum() + model.tool_offset.norm();
}

}  // namespace

TEST_CASE("batch kernels equal the single calls for every chart and a mixed robot with spacers", "[batch]") {
  const ccr::AngleConvention abs = ccr::AngleConvention::absolute, rel = ccr::AngleConvention::relative;
  struct Case {
    std::vector<Chart> kinds;
    ccr::AngleConvention angles;
    bool spacers, tool;
  };
  const std::vector<Case> cases = {
      {{Chart::paper, Chart::paper, Chart::paper}, rel, false, false},
      {{Chart::paper, Chart::paper, Chart::paper}, abs, true, true},
      {{Chart::inextensible, Chart::inextensible, Chart::inextensible}, rel, false, true},
      {{Chart::exponential, Chart::exponential, Chart::exponential}, abs, false, false},
      {{Chart::exponential_extensible, Chart::exponential_extensible, Chart::exponential_extensible}, abs, true, false},
      {{Chart::planar, Chart::planar, Chart::planar}, abs, false, false},
      {{Chart::planar_extensible, Chart::planar_extensible, Chart::planar_extensible}, abs, false, true},
      {{Chart::paper, Chart::exponential_extensible, Chart::planar, Chart::inextensible}, abs, true, true},
      {{Chart::inextensible, Chart::planar_extensible, Chart::paper}, rel, true, false},
  };
  std::mt19937 rng = ccr_test::make_rng("batch", "configurations", 16);
  for (std::size_t c = 0; c < cases.size(); ++c) {
    for (const ccr::CableModel cable_model : {ccr::CableModel::continuous, ccr::CableModel::discrete}) {
      ccr::RobotSpec<double> spec = robot(cases[c].kinds, cases[c].angles, cases[c].spacers, cases[c].tool);
      spec.cable_model = cable_model;
      spec.disk_thickness = cable_model == ccr::CableModel::discrete ? 0.002 : 0.0;
      const Model model = ccr_test::build<ccr::Dynamic>(spec);
      const long K = 41;  // not a multiple of any packet width
      const std::vector<double> Q = configurations(model, K, rng);
      for (const ccr::BatchIsa isa : kIsas) {
        Outputs o(model, K);
        ccr::BatchEvaluator<double, ccr::Dynamic> batch(model, 1, isa);
        batch.evaluate(Q.data(), K, o.view());
        INFO("case " << c << ", " << ccr::to_string(cable_model) << ", " << ccr::to_string(batch.isa()));
        for (long k = 0; k < K; ++k) check_row(model, Q.data() + k * model.dof(), o, k, length_scale(model));
      }
    }
  }
}

namespace {

/// Evaluates Q on a model of N sections built from spec with only the outputs `pick` keeps
/// of a full view (the kernels keep less of the chain when no Jacobian is asked for), and
/// checks each kept output against `all`, the full evaluation on the Dynamic model, within
/// 1e-15 of the length scale (the paths differ only in what they store, so by round-off
/// only where the compiler contracts them differently).
template <int N, typename Pick>
void check_subset(const ccr::RobotSpec<double>& spec, const std::vector<double>& Q, long K, Outputs& all,
                  double scale, ccr::BatchIsa isa, Pick&& pick) {
  const ccr::Model<double, N> model = ccr_test::build<N>(spec);
  Outputs o(ccr_test::build<ccr::Dynamic>(spec), K);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::vector<double>* v : {&o.positions, &o.rotations, &o.J_x, &o.J_w, &o.lengths, &o.deltas, &o.bends})
    std::fill(v->begin(), v->end(), nan);  // what is not asked for stays NaN
  ccr::BatchOutput<double> out = o.view();
  pick(out);
  ccr::BatchEvaluator<double, N>(model, 1, isa).evaluate(Q.data(), K, out);
  auto near = [&](const std::vector<double>& got, const std::vector<double>& want, const double* asked, double tol) {
    for (std::size_t i = 0; i < got.size(); ++i) {
      INFO("entry " << i);
      if (!asked) {
        REQUIRE(std::isnan(got[i]));
      } else if (std::isnan(want[i])) {
        REQUIRE(std::isnan(got[i]));
      } else {
        REQUIRE(std::abs(got[i] - want[i]) <= tol * std::max(1.0, std::abs(want[i])));
      }
    }
  };
  const double tol = 1e-15 * scale;
  near(o.positions, all.positions, out.positions, tol);
  near(o.rotations, all.rotations, out.rotations, 1e-15);
  near(o.J_x, all.J_x, out.position_jacobians, tol);
  near(o.J_w, all.J_w, out.orientation_jacobians, 1e-15);
  near(o.lengths, all.lengths, out.cable_lengths, tol);
  near(o.deltas, all.deltas, out.cable_deltas, tol);
  near(o.bends, all.bends, out.cable_deltas_bend, tol);
  if (out.status) {
    CHECK(o.status == all.status);
  }
}

}  // namespace

TEST_CASE("any subset of the outputs equals the full evaluation, fixed and Dynamic sizes", "[batch]") {
  using ccr::AngleConvention;
  struct Case {
    std::vector<Chart> kinds;
    AngleConvention angles;
    bool spacers, tool;
  };
  const std::vector<Case> cases = {
      {{Chart::paper, Chart::paper, Chart::paper}, AngleConvention::absolute, false, false},  // the fixture's kind
      {{Chart::paper, Chart::paper, Chart::paper}, AngleConvention::relative, true, true},
      {{Chart::inextensible, Chart::inextensible, Chart::inextensible}, AngleConvention::relative, false, true},
      {{Chart::exponential, Chart::exponential, Chart::exponential}, AngleConvention::absolute, true, false},
      {{Chart::planar_extensible, Chart::planar_extensible, Chart::planar_extensible}, AngleConvention::absolute, false, true},
      {{Chart::paper, Chart::exponential_extensible, Chart::planar}, AngleConvention::absolute, true, true},
  };
  std::mt19937 rng = ccr_test::make_rng("batch", "output subsets", 19);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const ccr::RobotSpec<double> spec = robot(cases[c].kinds, cases[c].angles, cases[c].spacers, cases[c].tool);
    const Model model = ccr_test::build<ccr::Dynamic>(spec);
    const long K = 37;
    std::vector<double> Q = configurations(model, K, rng);
    Q[std::size_t(5 * model.dof())] = nan;  // one invalid row: NaN in every output asked for
    Outputs all(model, K);
    ccr::BatchEvaluator<double, ccr::Dynamic>(model, 1).evaluate(Q.data(), K, all.view());
    for (long k = 0; k < K; ++k) check_row(model, Q.data() + k * model.dof(), all, k, length_scale(model));
    const double scale = length_scale(model);
    using Out = ccr::BatchOutput<double>;
    const std::vector<std::pair<const char*, void (*)(Out&)>> subsets = {
        {"tip frame", [](Out& o) { o.position_jacobians = o.orientation_jacobians = nullptr; o.cable_lengths = o.cable_deltas = o.cable_deltas_bend = nullptr; }},
        {"tip position alone", [](Out& o) { o = Out{o.positions}; }},
        {"tip and cables", [](Out& o) { o.position_jacobians = o.orientation_jacobians = nullptr; }},
        {"position Jacobian alone", [](Out& o) { Out p; p.position_jacobians = o.position_jacobians; o = p; }},
        {"orientation Jacobian and status", [](Out& o) { Out p; p.orientation_jacobians = o.orientation_jacobians; p.status = o.status; o = p; }},
    };
    for (const auto& subset : subsets)
      for (const ccr::BatchIsa isa : kIsas) {
        INFO("case " << c << ", " << subset.first << ", " << ccr::to_string(isa));
        check_subset<ccr::Dynamic>(spec, Q, K, all, scale, isa, subset.second);
        check_subset<3>(spec, Q, K, all, scale, isa, subset.second);
      }
  }
}

TEST_CASE("a bad configuration gets the single call's status and leaves its neighbours alone", "[batch]") {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const Model model = ccr_test::build<ccr::Dynamic>(
      robot({Chart::paper, Chart::exponential_extensible, Chart::planar_extensible}, ccr::AngleConvention::absolute,
            true, false));
  const int m = model.dof();  // paper (kappa, beta, theta), (u, v, s), (beta, s)
  std::mt19937 rng = ccr_test::make_rng("batch", "bad lanes", 17);
  const long K = 23;
  std::vector<double> Q = configurations(model, K, rng);
  // Every lane position of a packet bad in turn, alone and beside another bad one.
  const std::vector<std::pair<long, std::pair<int, double>>> bad = {
      {1, {0, nan}},   {2, {0, 0.0}},  {4, {1, -0.5}}, {5, {5, -0.1}}, {6, {7, 0.0}},
      {9, {3, inf}},   {10, {6, nan}}, {11, {2, inf}}, {15, {4, -inf}}, {22, {0, -1.0}}};
  for (const auto& b : bad) Q[static_cast<std::size_t>(b.first * m + b.second.first)] = b.second.second;
  for (const ccr::BatchIsa isa : kIsas) {  // packets of 2 and of 4
    Outputs o(model, K);
    ccr::BatchEvaluator<double, ccr::Dynamic> batch(model, 1, isa);
    batch.evaluate(Q.data(), K, o.view());
    INFO(ccr::to_string(batch.isa()) << ", " << batch.lanes() << " lanes");
    long invalid = 0;
    for (long k = 0; k < K; ++k) {
      check_row(model, Q.data() + k * m, o, k, length_scale(model));
      invalid += o.status[k] == ccr::Status::invalid_input ? 1 : 0;
    }
    CHECK(invalid == static_cast<long>(bad.size()));  // each edit above leaves its chart
  }
}

namespace {

/// The bits of every output of a and b equal (NaN rows included).
void require_identical(const Outputs& a, const Outputs& b) {
  const auto same = [](const std::vector<double>& x, const std::vector<double>& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0;
  };
  CHECK(a.status == b.status);
  CHECK(same(a.positions, b.positions));
  CHECK(same(a.rotations, b.rotations));
  CHECK(same(a.J_x, b.J_x));
  CHECK(same(a.J_w, b.J_w));
  CHECK(same(a.lengths, b.lengths));
  CHECK(same(a.deltas, b.deltas));
  CHECK(same(a.bends, b.bends));
}

/// Q evaluated by the AVX2 variant and by the baseline one on a model of N sections.
template <int N>
void compare_variants(const ccr::RobotSpec<double>& spec, const std::vector<double>& Q, long K) {
  const ccr::Model<double, N> model = ccr_test::build<N>(spec);
  const Model dynamic = ccr_test::build<ccr::Dynamic>(spec);
  Outputs wide(dynamic, K), base(dynamic, K);
  ccr::BatchEvaluator<double, N> avx2(model, 2, ccr::BatchIsa::avx2), baseline(model, 2, ccr::BatchIsa::baseline);
  REQUIRE(avx2.isa() == ccr::BatchIsa::avx2);
  CHECK(avx2.lanes() == 4);
  CHECK(baseline.isa() == ccr::BatchIsa::baseline);
  CHECK(baseline.lanes() == ccr::kBatchLanes);
  avx2.evaluate(Q.data(), K, wide.view());
  baseline.evaluate(Q.data(), K, base.view());
  require_identical(wide, base);
}

}  // namespace

TEST_CASE("the AVX2 variant of a baseline build gives the baseline's results bit for bit", "[batch][isa]") {
  CHECK(ccr::resolve_batch_isa(ccr::BatchIsa::baseline) == ccr::BatchIsa::baseline);
  CHECK(ccr::resolve_batch_isa(ccr::BatchIsa::automatic) == ccr::resolve_batch_isa(ccr::BatchIsa::avx2));
  if (!ccr::batch_avx2_available()) {
    CHECK(ccr::resolve_batch_isa(ccr::BatchIsa::avx2) == ccr::BatchIsa::baseline);
    WARN("no AVX2 variant in this build or no AVX2 on this processor: the comparison does not run");
    return;
  }
  CHECK(ccr::resolve_batch_isa(ccr::BatchIsa::automatic) == ccr::BatchIsa::avx2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::mt19937 rng = ccr_test::make_rng("batch", "variants", 21);
  for (const auto& kinds : std::vector<std::vector<Chart>>{{Chart::paper, Chart::paper, Chart::paper},
                                                           {Chart::exponential, Chart::exponential, Chart::exponential},
                                                           {Chart::inextensible, Chart::planar, Chart::paper}}) {
    const bool exponential = kinds[0] == Chart::exponential;  // (defined in absolute angles only)
    const ccr::RobotSpec<double> spec =
        robot(kinds, exponential ? ccr::AngleConvention::absolute : ccr::AngleConvention::relative, true, true);
    const Model model = ccr_test::build<ccr::Dynamic>(spec);
    const long K = 1031;  // many chunks, then a partial packet of either width
    std::vector<double> Q = configurations(model, K, rng);
    for (const long bad : {3L, 514L, 1030L}) Q[std::size_t(bad * model.dof() + 1)] = nan;
    INFO(ccr::to_string(kinds[0]) << " ...");
    compare_variants<ccr::Dynamic>(spec, Q, K);
    compare_variants<3>(spec, Q, K);
  }
}

TEST_CASE("batch results do not depend on the thread count", "[batch]") {
  const Model model = ccr_test::build<ccr::Dynamic>(
      robot({Chart::paper, Chart::inextensible, Chart::exponential}, ccr::AngleConvention::absolute, true, true));
  std::mt19937 rng = ccr_test::make_rng("batch", "threads", 18);
  const long K = 1601;  // enough chunks of work for 3 threads (useful_threads), and a partial packet
  const std::vector<double> Q = configurations(model, K, rng);
  Outputs one(model, K);
  ccr::BatchEvaluator<double, ccr::Dynamic>(model, 1).evaluate(Q.data(), K, one.view());
  for (long k = 0; k < K; k += 7) check_row(model, Q.data() + k * model.dof(), one, k, length_scale(model));
  for (const int threads : {2, 3}) {
    Outputs many(model, K);
    ccr::BatchEvaluator<double, ccr::Dynamic> batch(model, threads);
    CHECK(batch.threads() == threads);
    batch.evaluate(Q.data(), K, many.view());
    INFO(threads << " threads");
    CHECK(many.status == one.status);
    CHECK(many.positions == one.positions);
    CHECK(many.J_x == one.J_x);
    CHECK(many.lengths == one.lengths);
  }
}

TEST_CASE("a shared pool runs each chunk once on at most the threads asked for", "[batch][threads]") {
  ccr::ThreadPool pool(3);
  REQUIRE(pool.size() == 3);
  for (const int limit : {1, 2, 3, 0, 7}) {
    const long chunks = 200;
    std::vector<std::atomic<int>> runs(chunks);
    std::vector<int> worker_of(chunks, -1);
    pool.run(
        chunks,
        [&](long c, int worker) {
          runs[std::size_t(c)].fetch_add(1);
          worker_of[std::size_t(c)] = worker;
        },
        limit);
    const int allowed = limit <= 0 || limit > 3 ? 3 : limit;
    INFO("limit " << limit);
    for (long c = 0; c < chunks; ++c) {
      REQUIRE(runs[std::size_t(c)].load() == 1);
      REQUIRE(worker_of[std::size_t(c)] >= 0);
      REQUIRE(worker_of[std::size_t(c)] < allowed);
    }
  }
  // Two evaluators of different robots on the one pool, one after the other, with the
  // results of evaluators of their own.
  const Model a = ccr_test::build<ccr::Dynamic>(
      robot({Chart::paper, Chart::inextensible, Chart::exponential}, ccr::AngleConvention::absolute, true, true));
  const Model b = ccr_test::build<ccr::Dynamic>(
      robot({Chart::planar, Chart::paper}, ccr::AngleConvention::relative, false, false));
  std::mt19937 rng = ccr_test::make_rng("batch", "shared pool", 20);
  for (const Model* model : {&a, &b}) {
    const long K = 1077;  // enough for 2 threads
    const std::vector<double> Q = configurations(*model, K, rng);
    Outputs own(*model, K), shared(*model, K);
    ccr::BatchEvaluator<double, ccr::Dynamic>(*model, 1).evaluate(Q.data(), K, own.view());
    ccr::BatchEvaluator<double, ccr::Dynamic> on_pool(*model, pool, 2);
    CHECK(on_pool.threads() == 2);
    on_pool.evaluate(Q.data(), K, shared.view());
    CHECK(shared.status == own.status);
    CHECK(shared.positions == own.positions);
    CHECK(shared.J_w == own.J_w);
    CHECK(shared.deltas == own.deltas);
  }
  CHECK(ccr::BatchEvaluator<double, ccr::Dynamic>(a, pool, 0).threads() == 3);
  CHECK(ccr::BatchEvaluator<double, ccr::Dynamic>(a, pool, 9).threads() == 3);
}

TEST_CASE("a batch takes a further thread only for enough work of its own", "[batch][threads]") {
  using E = ccr::BatchEvaluator<double, 3>;
  const long per_thread = E::kChunk * E::kChunksPerThread;  // configurations that pay for a thread
  CHECK(E::useful_threads(0, 4) == 1);
  CHECK(E::useful_threads(1, 4) == 1);
  CHECK(E::useful_threads(2 * per_thread - E::kChunk, 4) == 1);  // 15 chunks
  CHECK(E::useful_threads(2 * per_thread - 1, 4) == 2);          // 16, the last partial
  CHECK(E::useful_threads(2 * per_thread, 4) == 2);
  CHECK(E::useful_threads(3 * per_thread, 4) == 3);
  CHECK(E::useful_threads(100 * per_thread, 4) == 4);
  CHECK(E::useful_threads(100 * per_thread, 1) == 1);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  CHECK(E::useful_threads(1000 * per_thread, 0) == std::min(cores, 1000));
}

TEST_CASE("the lanes' sincos equals the scalar sincos lane by lane", "[batch][sincos]") {
  constexpr int W = ccr::kBatchLanes;
  using L = ccr::Lanes<double, W>;
  std::mt19937 rng = ccr_test::make_rng("batch", "angles", 19);
  std::uniform_real_distribution<double> small(-1.0, 1.0), large(-2e6, 2e6), unit(0.0, 1.0);
  const double specials[] = {0.0, -0.0, 0.785398163397448279, 1.5707963267948966, -3.141592653589793,
                             1e-300, 823549.6644, 823549.7, std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN(), 1e22, -7.0e5};
  std::vector<double> x(std::begin(specials), std::end(specials));
  for (int k = 0; k < 4000; ++k) {
    if (k % 3 == 0) {
      x.push_back(large(rng));
    } else {
      const double mantissa = small(rng);
      x.push_back(mantissa * std::pow(10.0, 3 * unit(rng)));
    }
  }
  for (std::size_t k = 0; k + W <= x.size(); k += W) {
    L a, s, c;
    for (int i = 0; i < W; ++i) a[i] = x[k + std::size_t(i)];
    ccr::sincos(a, s, c);
    for (int i = 0; i < W; ++i) {
      double s_ref, c_ref;
      ccr::detail::sincos(a[i], s_ref, c_ref);
      INFO("x = " << a[i]);
      if (std::isnan(s_ref)) {
        CHECK(std::isnan(s[i]));
        CHECK(std::isnan(c[i]));
      } else {
        CHECK(std::abs(s[i] - s_ref) <= 2.3e-16 * std::max(1e-300, std::abs(s_ref)));
        CHECK(std::abs(c[i] - c_ref) <= 2.3e-16 * std::max(1e-300, std::abs(c_ref)));
      }
    }
  }
}

TEST_CASE("a job wakes only the threads it may use, and a small batch none", "[batch][threads]") {
  // Counted by the pool itself (jobs_taken: each job a worker woke for), not timed.
  ccr::ThreadPool pool(3);
  REQUIRE(pool.size() == 3);
  pool.run(300, [](long, int) {}, 3);  // every worker has started and taken one job
  CHECK(pool.jobs_taken(1) == 1);
  CHECK(pool.jobs_taken(2) == 1);
  // 1000 jobs limited to 2 threads: worker 1 takes every one, worker 2 none.
  std::atomic<long> chunks{0};
  for (int k = 0; k < 1000; ++k) pool.run(64, [&](long, int) { chunks.fetch_add(1); }, 2);
  CHECK(chunks.load() == 64000);
  CHECK(pool.jobs_taken(1) == 1001);
  CHECK(pool.jobs_taken(2) == 1);
  // 1000 batch calls of 100 rows on the pool's 3 threads: useful_threads(100) is 1, so no
  // worker takes part.
  const Model model = ccr_test::build<ccr::Dynamic>(
      robot({Chart::paper, Chart::inextensible, Chart::exponential}, ccr::AngleConvention::absolute, true, true));
  std::mt19937 rng = ccr_test::make_rng("batch", "sleeping workers", 21);
  const long K = 100;
  const std::vector<double> Q = configurations(model, K, rng);
  Outputs out(model, K);
  ccr::BatchEvaluator<double, ccr::Dynamic> batch(model, pool, 0);
  REQUIRE(batch.threads() == 3);
  for (int k = 0; k < 1000; ++k) batch.evaluate(Q.data(), K, out.view());
  CHECK(pool.jobs_taken(1) == 1001);
  CHECK(pool.jobs_taken(2) == 1);
}
