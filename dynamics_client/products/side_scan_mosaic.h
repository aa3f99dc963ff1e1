// The side-scan mosaic: every ping's levels, slant-range corrected onto a flat seabed
// under the transducer and dropped into a ground-range grid.
//
// Per ping and channel: the altitude a is the slant range of the first bottom return
// (the first sample whose level rises halfway from the water column's, the median of
// the first 2 % of samples, to the channel's peak); the water column before it is
// dropped; sample k (slant range r = (k + 1/2) sample_spacing_m) lies at ground range
// g = sqrt(r^2 - a^2) along the horizontal projection of the transducer's acoustic axis,
// a below the transducer. The flat-seabed assumption is the usual one of side-scan
// processing: over relief, samples land where a flat seabed would put them.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "bathyray/v1/side_scan.pb.h"

namespace bathyray {

// The slant range of the first bottom return in levels (dB, index 0 at the transducer),
// or none when the channel never rises above its water column by min_rise_db.
std::optional<double> FirstReturnRange(std::span<const float> levels_db, double sample_spacing_m,
                                       double min_rise_db = 6.0);

// Appends the seabed points p_W and levels (dB after TVG) of one ping's two channels;
// a channel without a bottom return adds nothing.
void AppendMosaicSamples(const v1::SideScanResult& ping, std::vector<Eigen::Vector3d>* points_W,
                         std::vector<float>* levels_db);

}  // namespace bathyray
