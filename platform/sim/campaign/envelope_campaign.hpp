// campaign --variant envelope: every run drawn from the operating envelope's documented ranges
// (the table below, printed by `campaign --print-envelope-ranges` into docs/autonomy.md):
// platform size, height and yaw, distractor boxes, textures (procedural and photographs),
// light and exposure, calibration error (what the flight camera table believes against the
// true camera), vehicle model, pose latency, search and ingress hints, opening size and
// height, room depth and crates. Slices draw one group only on top of the nominal campaign's
// run: --slice calibration, --slice hints.
//
// Each draw is checked fair before it is flown (the gear fits the top with margin, the target
// lies inside the searched area, no other box covers or touches the target, crates stay out of
// the pass corridor); a draw that is not fair is drawn again (bounded tries).
//
// The drawn values go into the run (RunSpec::drawn -> SilReport::drawn -> its report JSON,
// runs/NAME.txt and the CSV), and the summary breaks success and error down by bins of them
// (envelope_bins: summary.json "bins" and PNG plots).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "campaign_runs.hpp"

namespace campaign {

enum class EnvelopeSlice { kAll, kCalibration, kHints };
bool parse_envelope_slice(const std::string& text, EnvelopeSlice& out);
// The variant name a summary carries: "envelope", "envelope_calibration", "envelope_hints".
std::string envelope_variant_name(EnvelopeSlice s);
bool is_envelope_variant(const std::string& variant);

// One documented range: a drawn quantity, uniform in [lo, hi] (counts: an integer in
// [lo, hi]; choices: an index into the listed kinds).
struct EnvelopeRange {
  const char* key;
  const char* group;  // platform, looks, calibration, vehicle, hints, ingress
  double lo;
  double hi;
  const char* unit;
  const char* meaning;
};
std::size_t envelope_range_count();
const EnvelopeRange& envelope_range(std::size_t i);
// The ranges as the markdown table docs/autonomy.md shows.
std::string envelope_ranges_markdown();

// The image files (.jpg, .jpeg, .png) of dir, sorted by name; empty if none or unreadable.
std::vector<std::string> list_photos(const std::string& dir);

struct EnvelopeOptions {
  EnvelopeSlice slice = EnvelopeSlice::kAll;
  std::uint64_t seed = 1;
  std::vector<std::string> photos;  // photographs the looks draw from (empty: procedural only)
};

// Applies the envelope draws of run rs.index on top of the nominal campaign's run rs (built by
// make_landing / make_ingress with the same seed) and validates the result. False (with why on
// stderr) if no fair draw was found or the scenario does not validate.
bool draw_envelope_landing(RunSpec& rs, const EnvelopeOptions& o);
bool draw_envelope_ingress(RunSpec& rs, const EnvelopeOptions& o);

// The summary's breakdown by bins of the drawn values: a JSON object (text, for summary.json's
// "bins" key) and one PNG plot per binned quantity in out. Runs without the value are left out
// of that quantity's bins.
std::string envelope_bins(const std::vector<Result>& res, const std::string& out);

}  // namespace campaign
