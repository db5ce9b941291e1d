#pragma once
// Rauch-Tung-Striebel fixed-interval smoother over a stored forward run
// (Rauch, Tung & Striebel 1965, AIAA J. 3(8); Brown & Hwang 2012, Sec. 6.2;
// for the extended filter: Gelb 1974, Sec. 9.2), for nightly batch
// reprocessing of an RDEKF day.
//
// The forward filter records, at every step k, the filtered estimate
// x_k+ / P_k+, the transition Phi_k = Phi(t_k, t_k-1) of the step that led
// there and, when step k had a measurement update, the prediction x_k- / P_k-
// (otherwise x_k- = x_k+, P_k- = P_k+). Backwards from the last record:
//   C_k   = P_k+ Phi_k+1^T (P_k+1-)^-1
//   x_k^s = x_k+ + C_k (x_k+1^s - x_k+1-)
//   P_k^s = P_k+ + C_k (P_k+1^s - P_k+1-) C_k^T
// (for the extended filter, Phi is the linearised transition along the
// forward trajectory: the "extended RTS" smoother).
//
// Only the estimated ("active") states are stored and smoothed; the others
// keep their forward values and zero covariance. Segments: a record that
// starts a new segment (the first, or after a filter re-initialisation) is
// not linked to its predecessor, so each segment is smoothed on its own.
// Memory per record: n (x) + n(n+1)/2 (P+) + n^2 (Phi) doubles for the n
// active states, plus n + n(n+1)/2 at update steps; for the 8-state RDEKF
// at 1 s with 10 s measurements ~0.9 kB per step, ~80 MB for a day.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <numeric>
#include <vector>

#include "core/error.h"

namespace ogns::orbit {

template <int N>
class RtsSmoother {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;

  // `active`: indices of the estimated states (ascending); empty = all N.
  explicit RtsSmoother(std::vector<int> active = {}) : active_(std::move(active)) {
    if (active_.empty()) {
      active_.resize(N);
      std::iota(active_.begin(), active_.end(), 0);
    }
    n_ = static_cast<int>(active_.size());
    contiguous_ = true;
    for (int i = 0; i < n_; ++i) contiguous_ = contiguous_ && active_[i] == i;
  }

  int activeSize() const { return n_; }
  std::size_t size() const { return records_.size(); }
  bool smoothed() const { return smoothed_; }

  // Starts a segment at tau with the filtered x, P (initialisation).
  void start(double tau, const Vec& x, const Mat& p) {
    Record r;
    r.tau = tau;
    r.segment_start = true;
    r.x_full = x;
    r.x_offset = pushVector(x);
    r.p_offset = pushPacked(p);
    records_.push_back(r);
    smoothed_ = false;
  }
  // After a prediction step from the last record: the state at tau, the
  // transition matrix of the step and the predicted x, P.
  void predicted(double tau, const Mat& phi, const Vec& x_pred, const Mat& p_pred) {
    if (records_.empty()) {
      throw Error(ErrorCode::kInvalidArgument, "RTS smoother: predicted() before start()",
                  ErrorContext{"", 0, 0, "smoother", "start() first", "no record"});
    }
    Record r;
    r.tau = tau;
    r.x_full = x_pred;
    r.x_offset = pushVector(x_pred);
    r.p_offset = pushPacked(p_pred);
    r.phi_offset = pushFull(phi);
    records_.push_back(r);
    smoothed_ = false;
  }
  // A measurement update at the last record's time: the record's values
  // become the prediction and (x, p) the filtered estimate.
  void updated(const Vec& x, const Mat& p) {
    if (records_.empty()) {
      throw Error(ErrorCode::kInvalidArgument, "RTS smoother: updated() before start()",
                  ErrorContext{"", 0, 0, "smoother", "start() first", "no record"});
    }
    Record& r = records_.back();
    if (!r.segment_start && r.pred_x_offset == kNone) {
      r.pred_x_offset = r.x_offset;
      r.pred_p_offset = r.p_offset;
      r.x_offset = pushVector(x);
      r.p_offset = pushPacked(p);
    } else {
      writeVector(r.x_offset, x);
      writePacked(r.p_offset, p);
    }
    r.x_full = x;
    smoothed_ = false;
  }

  // Runs the backward pass in place. Throws Error(kNumerical) when a
  // predicted covariance is not positive definite.
  void smooth() {
    if (smoothed_ || records_.empty()) {
      smoothed_ = true;
      return;
    }
    dispatchSmooth<N>();
    smoothed_ = true;
  }

  // Reserves room for `records` records of which `updates` have a
  // measurement update (the forward run then appends without reallocating).
  void reserve(std::size_t records, std::size_t updates) {
    const std::size_t n = static_cast<std::size_t>(n_);
    const std::size_t packed = n * (n + 1) / 2;
    records_.reserve(records);
    values_.reserve(records * (n + packed + n * n) + updates * (n + packed));
  }

  double tau(std::size_t k) const { return records_[k].tau; }
  bool segmentStart(std::size_t k) const { return records_[k].segment_start; }
  bool hadUpdate(std::size_t k) const { return records_[k].pred_x_offset != kNone; }
  // The filtered estimate before smooth(), the smoothed one after.
  Vec state(std::size_t k) const {
    Vec x = records_[k].x_full;
    const double* v = values_.data() + records_[k].x_offset;
    forActive([&](auto at) {
      for (int i = 0; i < n_; ++i) x[at(i)] = v[i];
    });
    return x;
  }
  Mat covariance(std::size_t k) const {
    Mat p = Mat::Zero();
    const double* v = values_.data() + records_[k].p_offset;
    forActive([&](auto at) {
      for (int i = 0; i < n_; ++i)
        for (int j = i; j < n_; ++j) p(at(i), at(j)) = p(at(j), at(i)) = *v++;
    });
    return p;
  }

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  struct Record {
    double tau = 0.0;
    bool segment_start = false;
    Vec x_full = Vec::Zero();  // full state (inactive components)
    std::size_t x_offset = kNone, p_offset = kNone, phi_offset = kNone;
    std::size_t pred_x_offset = kNone, pred_p_offset = kNone;
  };

  // The backward pass with work matrices of M x M (M = the number of active
  // states at compile time, fixed-size Eigen types for N-4..N and >= 4;
  // Eigen::Dynamic = any other size,
  // fixed capacity N): no heap allocation per step.
  template <int M>
  void dispatchSmooth() {
    if constexpr (M >= 4 && M > N - 5) {
      if (n_ == M) {
        smoothImpl<M>();
        return;
      }
      dispatchSmooth<M - 1>();
    } else {
      smoothImpl<Eigen::Dynamic>();
    }
  }

  // Cholesky factor of a symmetric positive definite A = L L^T
  // (Golub & Van Loan 2013, Alg. 4.2.1; no pivoting needed for a positive
  // definite A) and the reciprocals of its diagonal, as plain loops so that
  // the small fixed sizes are unrolled. Only the lower triangle of A is
  // read and of L written. False when a pivot is not > 0 (A not positive
  // definite).
  template <class MatT, class VecT>
  static bool choleskyFactor(const MatT& a, MatT& l, VecT& inv_diag) {
    const int n = static_cast<int>(a.rows());
    for (int j = 0; j < n; ++j) {
      double d = a(j, j);
      for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
      if (!(d > 0.0)) return false;
      const double ljj = std::sqrt(d);
      l(j, j) = ljj;
      const double inv = 1.0 / ljj;
      inv_diag(j) = inv;
      for (int i = j + 1; i < n; ++i) {
        double s = a(i, j);
        for (int k = 0; k < j; ++k) s -= l(i, k) * l(j, k);
        l(i, j) = s * inv;
      }
    }
    return true;
  }
  // X <- A^-1 X = L^-T L^-1 X (forward, then back substitution) for the
  // factor of choleskyFactor; X row-major, so that each step is one
  // vectorised row operation over all right-hand sides.
  template <class MatT, class VecT, class RowMatT>
  static void choleskySolveInPlace(const MatT& l, const VecT& inv_diag, RowMatT& x) {
    const int n = static_cast<int>(l.rows());
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < i; ++k) x.row(i) -= l(i, k) * x.row(k);
      x.row(i) *= inv_diag(i);
    }
    for (int i = n - 1; i >= 0; --i) {
      for (int k = i + 1; k < n; ++k) x.row(i) -= l(k, i) * x.row(k);
      x.row(i) *= inv_diag(i);
    }
  }

  template <int M>
  void smoothImpl() {
    constexpr int kMax = M == Eigen::Dynamic ? N : M;
    using SVec = Eigen::Matrix<double, M, 1, 0, kMax, 1>;
    using SMat = Eigen::Matrix<double, M, M, 0, kMax, kMax>;
    const int n = n_;
    SVec xs_next(n), xpred_next(n), xf(n), xp(n), dx(n);
    SMat ps_next(n, n), ppred_next(n, n), phi_next(n, n), pf(n, n), pp(n, n), dp(n, n), ps(n, n);
    using SMatRow = Eigen::Matrix<double, M, M, Eigen::RowMajor, kMax, kMax>;
    SMat l(n, n), gt(n, n), c(n, n);
    SMatRow x(n, n);
    SVec inv_diag(n);
    // The last record of the run: smoothed = filtered.
    std::size_t k = records_.size() - 1;
    loadFiltered(k, xs_next, ps_next);
    loadPredicted(k, xpred_next, ppred_next);
    bool next_starts_segment = records_[k].segment_start;
    if (!next_starts_segment) loadFull(records_[k].phi_offset, phi_next);
    while (k > 0) {
      --k;
      loadFiltered(k, xf, pf);
      loadPredicted(k, xp, pp);
      if (!next_starts_segment) {
        // C^T = (P_k+1-)^-1 (Phi P_k+) by a Cholesky solve. The products
        // are lazyProduct: coefficient-wise, vectorised for the fixed sizes
        // (Eigen would otherwise take its blocked GEMM kernel for 8 x 8).
        if (!choleskyFactor(ppred_next, l, inv_diag)) {
          throw Error(ErrorCode::kNumerical, "RTS smoother: predicted covariance not positive definite",
                      ErrorContext{"", static_cast<std::int64_t>(k + 1), 0, "P-", "positive definite", "singular"});
        }
        gt.noalias() = pf.lazyProduct(phi_next.transpose());  // (Phi P+)^T, P+ symmetric
        x = gt.transpose();                                   // Phi P+ (a plain copy: x is row-major)
        choleskySolveInPlace(l, inv_diag, x);                 // C^T
        c = x.transpose();                                    // (a plain copy again)
        // x^s = x+ + C (x_k+1^s - x_k+1-), P^s = P+ + C (P_k+1^s - P_k+1-) C^T
        dx = xs_next - xpred_next;
        xs_next.noalias() = xf + c * dx;
        dp = ps_next - ppred_next;
        ps.noalias() = c.lazyProduct(dp);
        ps_next = pf;
        ps_next.noalias() += ps.lazyProduct(c.transpose());
        ps = 0.5 * (ps_next + ps_next.transpose());
        ps_next = ps;
      } else {
        xs_next = xf;
        ps_next = pf;
      }
      xpred_next = xp;
      ppred_next = pp;
      next_starts_segment = records_[k].segment_start;
      if (!next_starts_segment) loadFull(records_[k].phi_offset, phi_next);
      // Overwrite record k's filtered values with the smoothed ones (the
      // filtered/predicted values of k are held in xpred_next/ppred_next
      // and were read before).
      storeSmoothed(k, xs_next, ps_next);
    }
  }

  // Appends `count` doubles and returns a pointer to the first.
  double* grow(std::size_t count, std::size_t& offset) {
    offset = values_.size();
    values_.grow(count);
    return values_.data() + offset;
  }
  // The copies between the full N-state quantities and the stored active
  // ones: `at(i)` maps an active index to the full one. With the active
  // states a prefix 0..n-1 (the RDEKF's [r v cb cf] and its extensions in
  // order) the mapping is the identity and the indirection is left out.
  template <class F>
  void forActive(F&& f) const {
    if (contiguous_) {
      f([](int i) { return i; });
    } else {
      f([this](int i) { return active_[i]; });
    }
  }
  std::size_t pushVector(const Vec& x) {
    std::size_t o = 0;
    double* v = grow(static_cast<std::size_t>(n_), o);
    forActive([&](auto at) {
      for (int i = 0; i < n_; ++i) v[i] = x[at(i)];
    });
    return o;
  }
  void writeVector(std::size_t o, const Vec& x) {
    forActive([&](auto at) {
      for (int i = 0; i < n_; ++i) values_[o + i] = x[at(i)];
    });
  }
  std::size_t pushPacked(const Mat& p) {
    std::size_t o = 0;
    double* v = grow(static_cast<std::size_t>(n_ * (n_ + 1) / 2), o);
    forActive([&](auto at) {
      for (int i = 0; i < n_; ++i)
        for (int j = i; j < n_; ++j) *v++ = p(at(i), at(j));
    });
    return o;
  }
  void writePacked(std::size_t o, const Mat& p) {
    forActive([&](auto at) {
      for (int i = 0; i < n_; ++i)
        for (int j = i; j < n_; ++j) values_[o++] = p(at(i), at(j));
    });
  }
  std::size_t pushFull(const Mat& m) {
    std::size_t o = 0;
    double* v = grow(static_cast<std::size_t>(n_ * n_), o);
    forActive([&](auto at) {  // column-major, as loadFull reads it
      for (int j = 0; j < n_; ++j)
        for (int i = 0; i < n_; ++i) *v++ = m(at(i), at(j));
    });
    return o;
  }
  template <class MatT>
  void loadFull(std::size_t o, MatT& m) const {
    const int n = static_cast<int>(m.rows());
    using Stored = Eigen::Matrix<double, MatT::RowsAtCompileTime, MatT::ColsAtCompileTime>;
    m = Eigen::Map<const Stored>(values_.data() + o, n, n);
  }
  template <class MatT>
  void loadPackedInto(std::size_t o, MatT& p) const {
    const int n = static_cast<int>(p.rows());
    const double* v = values_.data() + o;
    for (int i = 0; i < n; ++i)
      for (int j = i; j < n; ++j) p(i, j) = p(j, i) = *v++;
  }
  template <class VecT>
  void loadVectorInto(std::size_t o, VecT& x) const {
    const int n = static_cast<int>(x.rows());
    const double* v = values_.data() + o;
    for (int i = 0; i < n; ++i) x(i) = v[i];
  }
  // (In the packed and vector copies m.rows() = n_ is a compile-time
  // constant for the fixed sizes: the loops unroll.)
  template <class VecT, class MatT>
  void loadFiltered(std::size_t k, VecT& x, MatT& p) const {
    loadVectorInto(records_[k].x_offset, x);
    loadPackedInto(records_[k].p_offset, p);
  }
  template <class VecT, class MatT>
  void loadPredicted(std::size_t k, VecT& x, MatT& p) const {
    const Record& r = records_[k];
    if (r.pred_x_offset == kNone) {
      loadFiltered(k, x, p);
    } else {
      loadVectorInto(r.pred_x_offset, x);
      loadPackedInto(r.pred_p_offset, p);
    }
  }
  template <class VecT, class MatT>
  void storeSmoothed(std::size_t k, const VecT& x, const MatT& p) {
    // The filtered and predicted values of k were read before this call (a
    // record without update shares one slot for both), so the slot can take
    // the smoothed values.
    Record& r = records_[k];
    const int n = static_cast<int>(x.rows());
    double* v = values_.data() + r.x_offset;
    for (int i = 0; i < n; ++i) v[i] = x(i);
    v = values_.data() + r.p_offset;
    for (int i = 0; i < n; ++i)
      for (int j = i; j < n; ++j) *v++ = p(i, j);
    forActive([&](auto at) {
      for (int i = 0; i < n_; ++i) r.x_full[at(i)] = x(i);
    });
  }

  std::vector<int> active_;
  int n_ = N;
  bool contiguous_ = false;  // active_ == 0..n_-1
  std::vector<Record> records_;
  // Doubles appended without value-initialisation (every slot is written
  // by its push right after it is grown): a std::vector's resize() would
  // zero the ~80 MB of a day's records first, a pass over memory as long as
  // the records themselves.
  class Values {
   public:
    std::size_t size() const { return size_; }
    double* data() { return buf_.get(); }
    const double* data() const { return buf_.get(); }
    double& operator[](std::size_t i) { return buf_[i]; }
    void reserve(std::size_t n) {
      if (n > cap_) reallocate(n);
    }
    void grow(std::size_t count) {
      if (size_ + count > cap_) reallocate(std::max({2 * cap_, size_ + count, std::size_t{1024}}));
      size_ += count;
    }

   private:
    void reallocate(std::size_t cap) {
      auto b = std::make_unique_for_overwrite<double[]>(cap);
      std::copy(buf_.get(), buf_.get() + size_, b.get());
      buf_ = std::move(b);
      cap_ = cap;
    }
    std::unique_ptr<double[]> buf_;
    std::size_t size_ = 0, cap_ = 0;
  };
  Values values_;
  bool smoothed_ = false;
};

}  // namespace ogns::orbit
