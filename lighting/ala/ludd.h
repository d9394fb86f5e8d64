#pragma once
// Local useful data density (paper 3, Eq. 1-2), on any point set: photon maps, agents, sensors.
//
//   Eq. (1)  delta_k = s_k / mean_k, with s_k the sample standard deviation (N - 1) of
//            criterion k over the N samples in a local sphere;
//   Eq. (2)  delta   = (sum over the K criteria of delta_k) / N.
//
// Means and variances are accumulated with Welford's algorithm (exact for constant values,
// stable under large offsets). Defined results: N < 2 gives delta_k = 0 (no deviation); all
// values equal gives 0; when |mean_k| <= 1e-6 rms_k (a mean near zero, e.g. signed values that
// cancel), the root mean square replaces |mean| in the denominator, so delta_k stays finite and
// still says "these values vary"; all values zero gives 0. The coefficient of variation uses
// |mean|, so negative criteria behave like positive ones.

#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "framework/graph/spatial_index.h"
#include "lighting/core/math.h"

namespace lighting {

class LuddAccumulator {
 public:
  explicit LuddAccumulator(std::size_t criteria)
      : n_(0), mean_(criteria, 0.0), m2_(criteria, 0.0), sq_(criteria, 0.0) {}
  // One sample: a value for each criterion.
  void add(std::span<const double> values);
  std::size_t samples() const { return n_; }
  std::size_t criteria() const { return mean_.size(); }
  double deltaK(std::size_t k) const;  // Eq. (1)
  double delta() const;                // Eq. (2)

 private:
  std::size_t n_;
  std::vector<double> mean_, m2_, sq_;  // running mean, sum of squared deviations, mean of squares
};

// LUDD of rows (N x criteria, row-major).
double ludd(std::span<const double> rows, std::size_t criteria, std::vector<double>* perCriterion = nullptr);

// LUDD of the points of `index` within `radius` of `centre`; value(i, k) is criterion k of
// point i. Returns 0 for fewer than two points; `samples` receives N.
double luddInSphere(const framework::SpatialIndex& index, const Vec3& centre, float radius,
                    std::size_t criteria, const std::function<double(std::uint32_t, std::size_t)>& value,
                    std::size_t* samples = nullptr);

}  // namespace lighting
