#pragma once
/// \file cable_travel.hpp
/// The cable travel |Delta L_j| <= cable_travel as a hard limit of the solver: the gradient
/// of each cable's limit, the projection of q back onto the travel (one least-squares
/// correction on the binding rows of J_l and the section limits, an active set, per
/// evaluation) and, when that does not converge within its cap, the shortened step. Every
/// loop has a cap given by the caller; each pass is one forward-kinematics evaluation,
/// counted. Allocates nothing.

#include <cmath>

#include "ccr/detail/spd_solver.hpp"
#include "ccr/limits.hpp"

namespace ccr {

/// Workspace of the cable-travel limit for one model (one per solver).
template <typename S, int N>
class CableTravel {
 public:
  using Joints = JointVector<S, N>;

  explicit CableTravel(const Model<S, N>& model)
      : unit_(CableVector<S, N>::Zero(model.cable_count)),
        jacobian_(RowJacobian::Zero(model.cable_count, model.dof())),
        row_ready_(RowIds::Zero(model.cable_count)),
        gradient_(Joints::Zero(model.dof())),
        push_(Joints::Zero(model.dof())),
        stage_(Joints::Zero(model.dof())),
        dq_(Joints::Zero(model.dof())),
        rows_(RowMatrix::Zero(row_capacity(model), model.dof())),
        value_(RowValues::Zero(row_capacity(model))),
        scale_(RowValues::Ones(row_capacity(model))),
        mu_(RowValues::Zero(row_capacity(model))),
        id_(RowIds::Zero(row_capacity(model))),
        working_(RowIds::Zero(row_capacity(model))),
        order_(RowIds::Zero(row_capacity(model))),
        binding_(RowIds::Zero(row_capacity(model))),
        gram_(Gram::Zero(row_capacity(model), row_capacity(model))) {}

  /// The rows one correction can collect: every cable and four limits per section.
  static int row_capacity(const Model<S, N>& model) { return model.cable_count + 4 * model.n; }

  /// cable_lengths at kin into cables. The gradients that follow, until the next lengths(),
  /// are rows of J_l at those lengths, each computed once (O(n + cables)) when first asked
  /// for, or all at once by push() (cable_jacobian, O(n cables)).
  Status lengths(const Model<S, N>& model, const KinematicsData<S, N>& kin, CableData<S, N>& cables) {
    caching_ = true;
    jacobian_ready_ = false;
    row_ready_.setZero();
    return cable_lengths(model, kin, cables);
  }

  /// a = dg/dq of cable j's travel limit g = cable_travel - |delta_j| (sign: of delta_j):
  /// since d(delta)/dq = -J_l, a = sign J_l^T e_j, in O(n + cables) (after lengths(): a
  /// row of J_l kept until the next lengths()).
  void gradient(const Model<S, N>& model, const KinematicsData<S, N>& kin, const CableData<S, N>& cables, int j,
                S sign, Joints& a) {
    if (!caching_ || (!jacobian_ready_ && !row_ready_[j])) {
      unit_.setZero();
      unit_[j] = S(1);
      if (cable_jacobian_transpose_times(model, kin, cables, unit_, a) == Status::invalid_input || !caching_) {
        a *= sign;
        return;
      }
      jacobian_.row(j) = a.transpose();
      row_ready_[j] = 1;
    }
    a = sign * jacobian_.row(j).transpose();
  }
  /// The gradient of cable j into this workspace's own buffer.
  const Joints& gradient(const Model<S, N>& model, const KinematicsData<S, N>& kin, const CableData<S, N>& cables,
                         int j, S sign) {
    gradient(model, kin, cables, j, sign, gradient_);
    return gradient_;
  }

  /// The cable travels' limit push of add_limit_push (objectives.hpp): sum over the cables
  /// inside the margin (g_j < m = limit_margin x cable_travel) of gain (m - g_j) a_j / |a_j|^2,
  /// at kin when `fresh`, else the last fresh one (cables done). Null when no cable is inside.
  const Joints* push(const Model<S, N>& model, const KinematicsData<S, N>& kin, const CableData<S, N>& cables,
                     S limit_margin, S gain, bool fresh) {
    if (!fresh) return push_active_ ? &push_ : nullptr;
    push_active_ = false;
    if (caching_ && !jacobian_ready_) jacobian_ready_ = cable_jacobian(model, kin, cables, jacobian_) != Status::invalid_input;
    const S margin = limit_margin * model.cable_travel;
    for_each_cable_limit(model, cables, [&](int j, S g, S sign) {
      if (!(g < margin)) return;
      gradient(model, kin, cables, j, sign, gradient_);
      const S a2 = gradient_.squaredNorm();
      if (!(a2 > S(0))) return;
      if (!push_active_) push_.setZero();
      push_active_ = true;
      push_.noalias() += (gain * (margin - g) / a2) * gradient_;
    });
    return push_active_ ? &push_ : nullptr;
  }

  /// Moves q back onto the cable travel where a cable exceeds it, with the section limits
  /// in the same active set: per correction, the minimal-norm dq with g_r + a_r . dq >= 0
  /// (a_r = dg_r/dq) for every limit r within 1 % of its bound (the cables' rows of J_l,
  /// the section limits), solved as a small active-set QP (correction()), then q += dq and
  /// the closed-form section projection. Each pass is one evaluation at the current q
  /// (added to evaluations); it stops when every excess is below 1e-12 of the travel, or
  /// after `evaluations_cap` evaluations (so at most evaluations_cap - 1 corrections, each
  /// at most `passes` QP solves, added to solves). Leaves kin and cables at q (the caller
  /// reads cable_excess there). Returns whether q changed.
  bool project(const Model<S, N>& model, KinematicsData<S, N>& kin, CableData<S, N>& cables, Joints& q,
               int evaluations_cap, int passes, int& evaluations, int& solves) {
    bool changed = false;
    for (int pass = 0;; ++pass) {
      ++evaluations;
      if (forward_kinematics(model, kin, q) == Status::invalid_input) return changed;
      lengths(model, kin, cables);
      if (!(cable_excess(model, cables) > S(1e-12) * model.cable_travel) || pass + 1 >= evaluations_cap) return changed;
      collect_rows(model, kin, cables);
      correction(passes, solves);
      q += dq_;
      project_to_limits(model, q);
      changed = true;
    }
  }

  /// q <- start + alpha (q - start) with the largest alpha in [0, 1] found by `halvings`
  /// bisection halvings that keeps every cable within its travel, then the section limits;
  /// start is taken as inside. halvings + 1 evaluations (added to evaluations). Leaves kin
  /// and cables at q.
  void shorten(const Model<S, N>& model, KinematicsData<S, N>& kin, CableData<S, N>& cables, const Joints& start,
               Joints& q, int halvings, int& evaluations) {
    S inside = S(0), outside = S(1);
    for (int it = 0; it < halvings; ++it) {
      const S alpha = (inside + outside) / S(2);
      stage_ = start + alpha * (q - start);
      project_to_limits(model, stage_);
      ++evaluations;
      const bool ok = forward_kinematics(model, kin, stage_) != Status::invalid_input &&
                      (lengths(model, kin, cables), cable_excess(model, cables) <= S(1e-12) * model.cable_travel);
      (ok ? inside : outside) = alpha;
    }
    stage_ = start + inside * (q - start);
    project_to_limits(model, stage_);
    q = stage_;
    ++evaluations;
    forward_kinematics(model, kin, q);
    lengths(model, kin, cables);
  }

 private:
  /// Constraints one correction can see: every cable and four limits per section.
  static constexpr int kMaxRows = times(kMaxCablesPerSection + 4, N);
  using RowMatrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxRows, times(3, N)>;
  using Gram = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxRows, kMaxRows>;
  using RowValues = Eigen::Matrix<S, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxRows, 1>;
  using RowIds = Eigen::Matrix<int, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxRows, 1>;

  /// Appends a row (identity id, value g, size scale) and returns it to be filled.
  auto add_row(int id, S g, S scale) {
    const int r = rows_count_++;
    id_[r] = id;
    value_[r] = g;
    scale_[r] = scale;
    return rows_.row(r);
  }

  /// The rows of the limits within 1 % of their bound at kin (cables done): a_r = dg_r/dq
  /// into rows_, g_r into value_, the limit's size into scale_, its identity into id_
  /// (cable j: j; the k-th limit of section i: cable_count + 4 i + k), rows_count_ rows.
  void collect_rows(const Model<S, N>& model, const KinematicsData<S, N>& kin, const CableData<S, N>& cables) {
    rows_count_ = 0;
    for_each_cable_limit(model, cables, [&](int j, S g, S sign) {
      if (!(g < S(0.01) * model.cable_travel)) return;
      gradient(model, kin, cables, j, sign, gradient_);
      add_row(j, g, model.cable_travel).noalias() = gradient_.transpose();
    });
    int section = -1, k = 0;
    for_each_section_limit(model, kin, [&](int i, S g, S scale, auto&& grad) {
      k = i == section ? k + 1 : 0;
      section = i;
      if (!(g < S(0.01) * scale)) return;
      const Vec3<S> a = grad();
      auto row = add_row(model.cable_count + 4 * i + k, g, scale);
      row.setZero();
      for (int c = 0; c < model.section_dof(i); ++c) row[model.offset(i) + c] = a[c];
    });
  }

  /// The minimal-norm dq_ with g_r + a_r . dq >= 0 for the collected rows (a least-squares
  /// QP): dq = A_W^T mu over a working set W with A_W A_W^T mu = -g_W, a row dropped while
  /// its multiplier is negative, the most violated row outside W added while one is; W
  /// starts from the violated rows and the rows of the last correction's binding set that
  /// sit at their bound. Each pass one Cholesky factorisation of A_W A_W^T (added to
  /// solves), at most `passes`; then dq_ is the last pass's. Rows dependent on W (pivot
  /// below 1e-12 of their squared norm) stay out of it.
  void correction(int passes, int& solves) {
    const int rows = rows_count_;
    for (int r = 0; r < rows; ++r) {
      bool warm = false;
      for (int b = 0; b < binding_count_; ++b) warm = warm || binding_[b] == id_[r];
      working_[r] = value_[r] < S(0) || (warm && value_[r] <= S(1e-7) * scale_[r]);
    }
    dq_.setZero();
    for (int pass = 0; pass < passes; ++pass) {
      ++solves;
      if (!solve_working_set()) continue;  // a multiplier < 0: that row left W
      int worst = -1;
      S worst_slack = S(0);
      for (int r = 0; r < rows; ++r) {
        if (working_[r]) continue;
        const S slack = (value_[r] + rows_.row(r).dot(dq_)) / scale_[r];
        if (slack < std::min(worst_slack, S(-1e-12))) {
          worst = r;
          worst_slack = slack;
        }
      }
      if (worst < 0) break;
      working_[worst] = 1;
    }
    binding_count_ = 0;
    for (int r = 0; r < rows; ++r)
      if (working_[r]) binding_[binding_count_++] = id_[r];
  }

  /// One pass of correction(): factors A_W A_W^T (Cholesky, dependent rows out of W),
  /// solves for mu and, when every mu >= 0, sets dq_ = A_W^T mu and returns true; else
  /// takes the most negative multiplier's row out of W and returns false.
  bool solve_working_set() {
    int w = 0;
    for (int r = 0; r < rows_count_; ++r)
      if (working_[r]) order_[w++] = r;
    // L L^T = A_W A_W^T, column by column; a dependent row leaves W.
    int kept = 0;
    for (int a = 0; a < w; ++a) {
      const auto row_a = rows_.row(order_[a]);
      for (int b = 0; b < kept; ++b) {
        S x = row_a.dot(rows_.row(order_[b]));
        for (int c = 0; c < b; ++c) x -= gram_(kept, c) * gram_(b, c);
        gram_(kept, b) = x / gram_(b, b);
      }
      S d = row_a.squaredNorm();
      const S d0 = d;
      for (int c = 0; c < kept; ++c) d -= gram_(kept, c) * gram_(kept, c);
      if (!(d > S(1e-12) * d0)) {
        working_[order_[a]] = 0;
        continue;
      }
      gram_(kept, kept) = std::sqrt(d);
      order_[kept++] = order_[a];
    }
    // L L^T mu = -g_W.
    for (int a = 0; a < kept; ++a) mu_[a] = -value_[order_[a]];
    detail::cholesky_solve_in_place(gram_, kept, mu_);
    int most_negative = -1;
    for (int a = 0; a < kept; ++a)
      if (mu_[a] < S(0) && (most_negative < 0 || mu_[a] < mu_[most_negative])) most_negative = a;
    if (most_negative >= 0) {
      working_[order_[most_negative]] = 0;
      return false;
    }
    dq_.setZero();
    for (int a = 0; a < kept; ++a) dq_.noalias() += mu_[a] * rows_.row(order_[a]).transpose();
    return true;
  }

  CableVector<S, N> unit_;          ///< e_j
  /// J_l, row-major: its rows are the gradients.
  using RowJacobian = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, times(kMaxCablesPerSection, N),
                                    times(3, N)>;
  RowJacobian jacobian_;            ///< J_l at the last lengths() (cables x m): every row once jacobian_ready_, else those in row_ready_
  bool caching_ = false;            ///< lengths() was used: gradients from jacobian_
  bool jacobian_ready_ = false;     ///< jacobian_ is at the last lengths()
  RowIds row_ready_;                ///< 1 for the rows of jacobian_ at the last lengths() (per cable)
  Joints gradient_;                 ///< one cable limit's gradient (m values)
  Joints push_;                     ///< the last fresh push() (m values), when push_active_
  bool push_active_ = false;        ///< a cable was inside the margin at the last fresh push()
  Joints stage_;                    ///< the bisection's trial configuration
  Joints dq_;                       ///< the last correction [units of q]
  RowMatrix rows_;                  ///< the collected rows a_r = dg_r/dq (rows_count_ of them)
  RowValues value_, scale_, mu_;    ///< g_r, the limit's size, the multipliers (in order_)
  RowIds id_, working_, order_;     ///< identities; 1 for rows in W; W's rows in factor order
  RowIds binding_;                  ///< the last correction's working set (identities), binding_count_ of them
  Gram gram_;                       ///< the Cholesky factor L of A_W A_W^T (lower triangle)
  int rows_count_ = 0, binding_count_ = 0;
};

}  // namespace ccr
