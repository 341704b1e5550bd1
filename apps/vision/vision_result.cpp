#include "vision_result.hpp"

namespace vision {

const char* to_string(Reject r) {
  switch (r) {
    case Reject::kNone: return "none";
    case Reject::kBadImage: return "bad_image";
    case Reject::kNoPose: return "no_pose";
    case Reject::kTooFewFeatures: return "too_few_features";
    case Reject::kNoReference: return "no_reference";
    case Reject::kSmallBaseline: return "small_baseline";
    case Reject::kTooFewMatches: return "too_few_matches";
    case Reject::kNoDominantPlane: return "no_dominant_plane";
    case Reject::kDegenerateHomography: return "degenerate_homography";
    case Reject::kNoPlatform: return "no_platform";
    case Reject::kNoDecomposition: return "no_decomposition";
    case Reject::kInconsistentMotion: return "inconsistent_motion";
    case Reject::kBadGeometry: return "bad_geometry";
    case Reject::kNoOpening: return "no_opening";
    case Reject::kPlatformAtEdge: return "platform_at_edge";
    case Reject::kCount: break;
  }
  return "unknown";
}

}  // namespace vision
