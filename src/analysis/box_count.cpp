#include "analysis/box_count.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "analysis/line_fit.hpp"
#include "analysis/nearest_spacing.hpp"

namespace crumble {

namespace {

// Centres checked and wrapped into the domain once, shared by all box sizes.
struct Prepared {
  std::vector<double> x, y, r;  // r empty for points
};

Prepared prepare(std::span<const double> x, std::span<const double> y, std::span<const double> radius,
                 const Domain& d, bool periodic_x) {
  d.validate();
  if (x.size() != y.size()) throw std::invalid_argument("box_count: x and y differ in length");
  if (!radius.empty() && radius.size() != x.size())
    throw std::invalid_argument("box_count: radius must be empty (points) or have one entry per point");
  if (x.empty()) throw std::invalid_argument("box_count: the point set is empty");
  const double w = d.width(), tol_x = 1e-12 * w, tol_y = 1e-12 * d.height();
  Prepared p;
  p.x.resize(x.size());
  p.y.assign(y.begin(), y.end());
  if (!radius.empty()) p.r.assign(radius.begin(), radius.end());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw std::invalid_argument("box_count: point " + std::to_string(i) + " is not finite");
    if (!radius.empty() && !(radius[i] >= 0 && std::isfinite(radius[i])))
      throw std::invalid_argument("box_count: radius of point " + std::to_string(i) + " must be finite and >= 0");
    double xi = x[i];
    if (periodic_x) xi = d.x0 + (xi - d.x0) - w * std::floor((xi - d.x0) / w);
    else if (xi < d.x0 - tol_x || xi > d.x1 + tol_x)
      throw std::invalid_argument("box_count: point " + std::to_string(i) + " has x = " + std::to_string(xi) +
                                  " outside [" + std::to_string(d.x0) + ", " + std::to_string(d.x1) + "]");
    if (y[i] < d.y0 - tol_y || y[i] > d.y1 + tol_y)
      throw std::invalid_argument("box_count: point " + std::to_string(i) + " has y = " + std::to_string(y[i]) +
                                  " outside [" + std::to_string(d.y0) + ", " + std::to_string(d.y1) + "]");
    p.x[i] = xi;
  }
  return p;
}

constexpr int max_columns = 1 << 24;

}  // namespace

int box_rows(const Domain& d, int columns) {
  const double rows = std::nearbyint(d.height() / d.width() * columns);
  if (!(rows <= max_columns))
    throw std::invalid_argument("box_count: more than " + std::to_string(max_columns) + " rows; raise min_size");
  return std::max(1, static_cast<int>(rows));
}

namespace {

// Marks boxes by linear index: a bit set for grids up to dense_limit boxes, else a
// list of indices sorted and made unique (memory follows the occupied boxes).
class BoxSet {
 public:
  explicit BoxSet(std::uint64_t boxes) : dense_(boxes <= dense_limit) {
    if (dense_) bits_.assign((boxes + 63) / 64, 0);
  }
  void mark(std::uint64_t k) {
    if (!dense_) return ids_.push_back(k);
    const std::uint64_t bit = std::uint64_t{1} << (k & 63);
    if (!(bits_[k >> 6] & bit)) bits_[k >> 6] |= bit, ++count_;
  }
  std::size_t count() {
    if (dense_) return count_;
    std::sort(ids_.begin(), ids_.end());
    return static_cast<std::size_t>(std::unique(ids_.begin(), ids_.end()) - ids_.begin());
  }

 private:
  static constexpr std::uint64_t dense_limit = std::uint64_t{1} << 26;
  bool dense_;
  std::vector<std::uint64_t> bits_, ids_;
  std::size_t count_ = 0;
};

std::size_t count_prepared(const Prepared& p, const Domain& d, bool periodic_x, int n) {
  if (n < 1 || n > max_columns)
    throw std::invalid_argument("box_count: the number of columns must be in [1, " + std::to_string(max_columns) +
                                "], got " + std::to_string(n));
  const int rows = box_rows(d, n);
  const double sx = d.width() / n, sy = d.height() / rows;
  BoxSet set(static_cast<std::uint64_t>(n) * static_cast<std::uint64_t>(rows));
  auto mark = [&](int c, int j) { set.mark(static_cast<std::uint64_t>(j) * n + static_cast<std::uint64_t>(c)); };
  auto col_of = [&](double v) { return static_cast<int>(std::floor((v - d.x0) / sx)); };
  auto row_of = [&](double v) { return static_cast<int>(std::floor((v - d.y0) / sy)); };
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double cx = p.x[i], cy = p.y[i], r = p.r.empty() ? 0.0 : p.r[i];
    if (r == 0.0) {
      mark(std::clamp(col_of(cx), 0, n - 1), std::clamp(row_of(cy), 0, rows - 1));
      continue;
    }
    // Boxes (closed rectangles) the open disc reaches; rows clipped to [y0, y1].
    int c0 = col_of(cx - r), c1 = col_of(cx + r);
    if (!periodic_x) c0 = std::max(c0, 0), c1 = std::min(c1, n - 1);
    const int j0 = std::clamp(row_of(std::max(cy - r, d.y0)), 0, rows - 1);
    const int j1 = std::clamp(row_of(std::min(cy + r, d.y1)), 0, rows - 1);
    const double r2 = r * r;
    for (int j = j0; j <= j1; ++j) {
      const double by0 = d.y0 + j * sy, by1 = d.y0 + (j + 1) * sy;
      const double dy = std::max({by0 - cy, 0.0, cy - by1});
      for (int c = c0; c <= c1; ++c) {
        // c is unwrapped: the box is at the disc's periodic image.
        const double bx0 = d.x0 + c * sx, bx1 = d.x0 + (c + 1) * sx;
        const double dx = std::max({bx0 - cx, 0.0, cx - bx1});
        if (dx * dx + dy * dy < r2) mark(((c % n) + n) % n, j);
      }
    }
  }
  return set.count();
}

std::vector<int> column_sequence(double width, double min_size, int per_octave) {
  if (!(min_size > 0) || !std::isfinite(min_size)) throw std::invalid_argument("box_count: min_size must be > 0");
  if (per_octave < 1) throw std::invalid_argument("box_count: sizes_per_octave must be >= 1");
  const double nmax_d = std::floor(width / min_size * (1 + 1e-12));
  const int nmax = static_cast<int>(std::clamp(nmax_d, 1.0, static_cast<double>(max_columns)));
  const int k = std::max(2, static_cast<int>(std::ceil(std::log2(static_cast<double>(nmax)) * per_octave)) + 1);
  std::vector<int> cols;
  for (int i = 0; i < k; ++i)
    cols.push_back(static_cast<int>(std::lround(std::pow(static_cast<double>(nmax), static_cast<double>(i) / (k - 1)))));
  return cols;
}

}  // namespace

std::size_t count_boxes(std::span<const double> x, std::span<const double> y, std::span<const double> radius,
                        const Domain& domain, bool periodic_x, int columns) {
  const Prepared p = prepare(x, y, radius, domain, periodic_x);
  return count_prepared(p, domain, periodic_x, columns);
}

BoxCountResult box_count(std::span<const double> x, std::span<const double> y, std::span<const double> radius,
                         const Domain& d, const BoxCountOptions& o) {
  const Prepared p = prepare(x, y, radius, d, o.periodic_x);
  const double w = d.width();
  BoxCountResult res;

  res.min_size = o.min_size;
  if (res.min_size <= 0) {
    if (!p.r.empty()) {
      double sum = 0;
      for (double r : p.r) sum += r;
      res.min_size = 2.0 * sum / static_cast<double>(p.r.size());
    } else {
      res.min_size = median_nearest_spacing(p.x, p.y, d, o.periodic_x);
    }
    // Coincident points or zero radii give no length scale: fall back to W / 64.
    if (!(res.min_size > 0)) res.min_size = w / 64.0;
  }

  std::vector<int> cols = o.columns.empty() ? column_sequence(w, res.min_size, o.sizes_per_octave) : o.columns;
  for (int c : cols)
    if (c < 1) throw std::invalid_argument("box_count: column counts must be >= 1");
  // Ascending size = descending column count.
  std::sort(cols.begin(), cols.end(), std::greater<>());
  cols.erase(std::unique(cols.begin(), cols.end()), cols.end());

  for (int c : cols) {
    const int rows = box_rows(d, c);
    res.columns.push_back(c);
    res.rows.push_back(rows);
    res.sizes.push_back(std::sqrt(w / c * (d.height() / rows)));
    res.counts.push_back(count_prepared(p, d, o.periodic_x, c));
  }

  // Centre counts for the occupancy cut (points: the same counts).
  Prepared centres = p;
  centres.r.clear();
  for (std::size_t i = 0; i < cols.size(); ++i)
    res.centre_counts.push_back(p.r.empty() ? res.counts[i] : count_prepared(centres, d, o.periodic_x, cols[i]));

  // Fit window: contiguous in the ascending sizes (occupancy falls as s shrinks).
  // The set's own extent (centres +- radii): a set smaller than the domain saturates
  // at boxes of its own size.
  double bx0 = 1e300, bx1 = -1e300, by0 = 1e300, by1 = -1e300;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double r = p.r.empty() ? 0.0 : p.r[i];
    bx0 = std::min(bx0, p.x[i] - r), bx1 = std::max(bx1, p.x[i] + r);
    by0 = std::min(by0, p.y[i] - r), by1 = std::max(by1, p.y[i] + r);
  }
  double ex = bx1 - bx0;
  if (o.periodic_x && !p.x.empty()) {
    // Wrapped in x: the shortest arc holding every centre, W minus the widest empty gap.
    std::vector<double> xs = p.x;
    std::sort(xs.begin(), xs.end());
    double gap = xs.front() + w - xs.back(), rmax = 0;
    for (std::size_t i = 1; i < xs.size(); ++i) gap = std::max(gap, xs[i] - xs[i - 1]);
    for (double r : p.r) rmax = std::max(rmax, r);
    ex = std::min(ex, w - gap + 2 * rmax);
  }
  res.extent = std::min({w, d.height(), std::max(ex, by1 - by0)});
  const double smax = o.fit_max_fraction * res.extent * (1 + 1e-9);
  const double smin = o.fit_min_size * (1 - 1e-9);
  const double npts = static_cast<double>(p.x.size());
  std::size_t first = res.sizes.size(), last = 0, below_max = 0;
  for (std::size_t i = 0; i < res.sizes.size(); ++i) {
    if (res.sizes[i] > smax) continue;
    below_max = i + 1;
    const bool occupied = o.min_occupancy <= 0 || npts >= o.min_occupancy * static_cast<double>(res.centre_counts[i]);
    if (res.sizes[i] >= smin && occupied) first = std::min(first, i), last = std::max(last, i);
  }
  if (first >= res.sizes.size() || last < first + 2) {
    if (below_max < 2)
      throw std::invalid_argument("box_count: the fit window holds fewer than two box sizes (min size " +
                                  std::to_string(res.min_size) + ", domain " + std::to_string(w) + " x " +
                                  std::to_string(d.height()) + ")");
    last = below_max - 1;
    first = last >= 2 ? last - 2 : 0;
    res.window_relaxed = true;
  }
  res.fit_first = first, res.fit_last = last;

  std::vector<double> lx, ly;
  for (std::size_t i = first; i <= last; ++i) {
    lx.push_back(std::log(1.0 / res.sizes[i]));
    ly.push_back(std::log(static_cast<double>(res.counts[i])));
  }
  const LineFit f = fit_line(lx, ly);
  res.fractal_dimension = f.slope, res.intercept = f.intercept, res.r2 = f.r2;
  return res;
}

}  // namespace crumble
