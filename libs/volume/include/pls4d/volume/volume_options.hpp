#pragma once
#include <cstdint>
#include <string>

namespace pls4d::volume {

// How past points are chosen (supplementary Sec. A).
enum class Strategy {
  kThing,       // points predicted as things only; uniform random cap at thing_budget
  kImportance,  // ratio of each past scan, p ~ objectness + offset, without replacement
  kDecay,       // importance sampling, per-scan shares n_i = e^i / sum_j e^j (i = tau-1 nearest)
  kStride,      // importance sampling on offsets 1, 3, 5, ... only
};

enum class Mode {
  kInference,  // predictions of the past scans drive the sampling
  kTraining,   // ground truth drives it; per past scan as many points as its ground-truth things
};

// What samples a past scan whose predictions have not arrived yet (the chain is late): the
// scan still joins the volume, so a late prediction never shortens the window.
enum class MissingPredictions {
  kNearest,  // objectness and class of the nearest point of the window's nearest-in-time scan
             // that has predictions (objects move little in 0.1 s); uniform when none has
  kUniform,  // every point alike: objectness 0, class unlabeled (sampling weight = offset)
};

// The most scans a volume can hold (tau's upper bound); the services reject messages with more.
inline constexpr int kMaxTau = 8;

// Options of VolumeBuilder; values live in config/volume.yaml, section `volume`.
struct VolumeOptions {
  Strategy strategy = Strategy::kImportance;
  int tau = 4;                // scans per volume, current included, 1..kMaxTau
  double ratio = 0.1;         // importance: share of each past scan's points within radius
  double offset = 0.1;        // sampling weight = objectness + offset (stuff keeps a chance)
  double radius = 51.0;       // [m] past points farther from the current sensor are dropped
  std::size_t thing_budget = 60000;  // thing strategy: most past points per volume
  float voxel_size = 0.06f;   // [m] joint grid subsampling (network's first level)
  std::uint64_t seed = 42;
  Mode mode = Mode::kInference;
  float objectness_sigma = 1.0f;  // [m] ground-truth objectness Gaussian
  MissingPredictions missing_predictions = MissingPredictions::kNearest;
};

const char* toString(Strategy strategy);
// "thing", "importance", "decay", "stride"; throws pls4d::Error (kConfig) naming `where`.
Strategy parseStrategy(const std::string& name, const std::string& where);

const char* toString(MissingPredictions fallback);
// "nearest", "uniform"; throws pls4d::Error (kConfig) naming `where`.
MissingPredictions parseMissingPredictions(const std::string& name, const std::string& where);

// Reads section `volume` of a YAML file (config/volume.yaml); every field is required and
// range-checked. Throws pls4d::Error (kIo, kConfig) naming the file and the field.
VolumeOptions loadVolumeOptions(const std::string& path);
// Throws kConfig naming `where` and the field when a value is out of range.
void validate(const VolumeOptions& options, const std::string& where);

}  // namespace pls4d::volume
