#include "dynamics_client/output/side_scan_waterfall.h"

#include <algorithm>
#include <cmath>

namespace bathyray {

DbGreyScale::DbGreyScale(double min_db, double span_db, int bits, Fraction fraction)
    : min_db_(min_db),
      span_db_(span_db),
      inv_span_db_(1.0 / span_db),
      top_(bits == 8 ? 255.0 : 65535.0),
      fraction_(fraction) {
  if (bits != 8 && bits != 16) {
    throw std::invalid_argument("waterfall grey levels: " + std::to_string(bits) +
                                " bits (8 or 16)");
  }
  if (!std::isfinite(min_db) || !std::isfinite(span_db) || !(span_db > 0.0)) {
    throw std::invalid_argument("waterfall grey levels: min_db " + std::to_string(min_db) +
                                " and span_db " + std::to_string(span_db) +
                                " must be finite, the span > 0");
  }
}

uint16_t DbGreyScale::operator()(float db) const {
  if (std::isnan(db)) return 0;
  const double offset_db = static_cast<double>(db) - min_db_;
  const double t = fraction_ == Fraction::kDivide ? offset_db / span_db_ : offset_db * inv_span_db_;
  return static_cast<uint16_t>(std::lround(std::clamp(t, 0.0, 1.0) * top_));
}

std::span<const uint8_t> LiveWaterfallRows::AddPing(std::span<const float> port_db,
                                                    std::span<const float> starboard_db,
                                                    int max_bins) {
  const int samples = static_cast<int>(std::max(port_db.size(), starboard_db.size()));
  if (samples == 0) return {};
  const int bins = std::min(samples, std::max(1, max_bins));
  scratch_.clear();
  for (float v : port_db) {
    if (std::isfinite(v)) scratch_.push_back(v);
  }
  for (float v : starboard_db) {
    if (std::isfinite(v)) scratch_.push_back(v);
  }
  if (!scratch_.empty()) {
    const auto at = [&](double q) {
      const size_t k = static_cast<size_t>(q * static_cast<double>(scratch_.size() - 1));
      std::nth_element(scratch_.begin(), scratch_.begin() + static_cast<long>(k), scratch_.end());
      return double{scratch_[k]};
    };
    const double lo = at(0.05), hi = at(0.995);
    if (!have_range_) {
      lo_db_ = lo;
      hi_db_ = hi;
      have_range_ = true;
    } else {
      lo_db_ += 0.1 * (lo - lo_db_);
      hi_db_ += 0.1 * (hi - hi_db_);
    }
  }
  const double span_db = have_range_ ? std::max(1.0, hi_db_ - lo_db_) : 1.0;
  const auto pool = [&](std::span<const float> levels, size_t bin) {
    const int n = static_cast<int>(levels.size());
    const int k = static_cast<int>(bin);
    const int a = k * n / bins, b = std::max(a + 1, (k + 1) * n / bins);
    double best = -INFINITY;
    for (int s = a; s < b && s < n; ++s) {
      if (std::isfinite(levels[static_cast<size_t>(s)])) {
        best = std::max(best, double{levels[static_cast<size_t>(s)]});
      }
    }
    if (!std::isfinite(best)) return uint8_t{0};
    return SaturateToU8(255.0 * (best - lo_db_) / span_db);
  };
  row_.assign(2 * static_cast<size_t>(bins), 0);
  FillWaterfallRow(std::span<uint8_t>(row_), [&](size_t k) { return pool(port_db, k); },
                   [&](size_t k) { return pool(starboard_db, k); });
  return row_;
}

}  // namespace bathyray
