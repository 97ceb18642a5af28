// Algorithm 1 of the letter (method.md section 3): which segment, and how far along it.
#include <stdexcept>

#include "ppfc/problems/path.hpp"

namespace ppfc::problems {

TrackedPoint track_segment(const Path& path, const Eigen::Vector3d& p, std::size_t k0) {
  const std::span<const Segment> segs = path.segments();
  if (k0 >= segs.size()) {
    throw std::out_of_range("track_segment: start index k0 out of range");
  }
  const std::size_t last = segs.size() - 1;
  std::size_t k = k0;
  double lambda = segs[k].e.dot(p - segs[k].p);
  const bool end_plane = path.segment_switching() == SegmentSwitching::kEndPlane;
  // Past the switching plane through the end point p_d,k+1 = p_d,k + dp_k e_k.
  auto past = [&](std::size_t j, double lam) {
    return end_plane ? lam > segs[j].length
                     : segs[j].switch_normal.dot(p - segs[j].p) >
                           segs[j].length * segs[j].switch_normal.dot(segs[j].e);
  };
  // Each pass increments k, which is bounded by `last`: at most last - k0 passes.
  while (k < last && past(k, lambda)) {
    ++k;
    lambda = segs[k].e.dot(p - segs[k].p);
    if (lambda < 0.0) {
      lambda = 0.0;
      break;
    }
  }
  TrackedPoint t;
  t.k = k;
  t.lambda = lambda;
  t.gamma = lambda / segs[k].length;
  t.arc_length = segs[k].arc_start + lambda;
  t.before_start = (k == 0 && lambda < 0.0);
  t.past_end = (k == last && lambda >= segs[k].length);
  return t;
}

SegmentTracker::SegmentTracker(const Path& path, std::size_t k0) : path_(&path) {
  reset(k0);
}

TrackedPoint SegmentTracker::update(const Eigen::Vector3d& p) {
  const TrackedPoint t = track_segment(*path_, p, k_);
  k_ = t.k;
  finished_ = finished_ || t.past_end;
  return t;
}

TrackedPoint SegmentTracker::peek(const Eigen::Vector3d& p) const {
  return track_segment(*path_, p, k_);
}

void SegmentTracker::reset(std::size_t k0) {
  if (k0 >= path_->num_segments()) {
    throw std::out_of_range("SegmentTracker: start index k0 out of range");
  }
  k_ = k0;
  finished_ = false;
}

}  // namespace ppfc::problems
