#include "pls4d/pipeline/volume_stage.hpp"

#include <spdlog/spdlog.h>

#include <string>

#include "pls4d/core/error.hpp"
#include "pls4d/volume/fallback_predictions.hpp"

namespace pls4d::pipeline {

VolumeStage::VolumeStage(const volume::VolumeOptions& options) : builder_(options) {}

void VolumeStage::push(alignment::AlignedScan current, std::optional<std::vector<std::uint32_t>> labels) {
  const bool continues = !window_.empty() && window_.front().scan.id.sequence == current.id.sequence &&
                         window_.front().scan.id.frame + 1 == current.id.frame;
  if (!continues) window_.clear();

  const FrameId id = current.id;
  prepared_.reset();  // of another front
  window_.push_front(Entry{std::move(current), std::move(labels), std::nullopt});
  const auto tau = static_cast<std::size_t>(builder_.options().tau);
  while (window_.size() > tau) window_.pop_back();
  for (auto it = early_.begin(); it != early_.end(); ++it) {
    if (it->first == id) {
      window_.front().predictions = std::move(it->second);
      early_.erase(it);
      break;
    }
  }
}

void VolumeStage::remember(alignment::AlignedScan scan) {
  // A scan sent again that is not newer than the window's newest (an upstream service restarted
  // and its durable topic resent its last samples) leaves the window as it is: pushed, it would
  // not follow the front, so it would clear the window and the predictions it holds, which are
  // not sent again (RecoveryTest's intermittent ego_align kill).
  if (!window_.empty() && window_.front().scan.id.sequence == scan.id.sequence &&
      scan.id.frame <= window_.front().scan.id.frame) {
    return;
  }
  push(std::move(scan), std::nullopt);
}

bool VolumeStage::hasPredictions(const FrameId& frame) const {
  for (const Entry& e : window_) {
    if (e.scan.id == frame) return e.predictions.has_value();
  }
  for (const auto& [id, p] : early_) {
    if (id == frame) return true;
  }
  return false;
}

volume::Volume VolumeStage::build(alignment::AlignedScan current, std::optional<std::vector<std::uint32_t>> labels) {
  push(std::move(current), std::move(labels));
  return buildPlaced();
}

void VolumeStage::place(alignment::AlignedScan current, std::optional<std::vector<std::uint32_t>> labels) {
  push(std::move(current), std::move(labels));
  if (window_.size() < 2 || window_[1].predictions) return;  // nothing to wait for: build at once
  std::vector<volume::WindowScan> scans;
  for (const Entry& e : window_) {
    scans.push_back({&e.scan, e.predictions ? &*e.predictions : nullptr, e.labels ? &*e.labels : nullptr});
  }
  try {
    prepared_ = builder_.prepare(scans);
  } catch (const Error&) {
    prepared_.reset();  // bad predictions: buildPlaced() builds in one go and reports them
  }
}

volume::Volume VolumeStage::buildPlaced() {
  // Reserved: the window borrows pointers into it.
  std::vector<volume::ScanPredictions> stand_ins;
  stand_ins.reserve(window_.size());
  std::string late;
  std::vector<volume::WindowScan> scans;
  scans.push_back({&window_.front().scan, nullptr, window_.front().labels ? &*window_.front().labels : nullptr});
  for (std::size_t o = 1; o < window_.size(); ++o) {
    const Entry& e = window_[o];
    const volume::ScanPredictions* p = e.predictions ? &*e.predictions : nullptr;
    if (p == nullptr) {
      stand_ins.push_back(standIn(o));
      p = &stand_ins.back();
      late += (late.empty() ? "" : ", ") + std::to_string(e.scan.id.frame);
    }
    scans.push_back({&e.scan, p, e.labels ? &*e.labels : nullptr});
  }
  last_stand_ins_ = stand_ins.size();
  if (!stand_ins.empty()) {
    spdlog::warn("volume of frame {}: past frame(s) {} have no predictions yet; sampled by the {} fallback",
                 window_.front().scan.id.frame, late, volume::toString(builder_.options().missing_predictions));
  }
  // The prepared draws stand while the older past scans keep their own predictions (a stand-in
  // for the newest one is fine: prepare() did not use it).
  bool use_prepared = prepared_.has_value();
  for (std::size_t o = 2; use_prepared && o < window_.size(); ++o) use_prepared = window_[o].predictions.has_value();
  volume::Volume v = builder_.build(scans, use_prepared ? &*prepared_ : nullptr);
  prepared_.reset();
  return v;
}

volume::ScanPredictions VolumeStage::standIn(std::size_t offset) const {
  const Entry& e = window_[offset];
  if (builder_.options().missing_predictions == volume::MissingPredictions::kNearest) {
    // The scan nearest in time that has predictions; of two as near, the newer.
    for (std::size_t d = 1; d < window_.size(); ++d) {
      for (const std::size_t c : {offset - d, offset + d}) {  // offset - d wraps below 0: out of range
        if (c < window_.size() && window_[c].predictions) {
          return volume::nearestPredictions(e.scan, window_[c].scan, *window_[c].predictions);
        }
      }
    }
  }
  return volume::uniformPredictions(e.scan.size());
}

void VolumeStage::setPredictions(const FrameId& frame, volume::ScanPredictions predictions) {
  for (std::size_t o = 0; o < window_.size(); ++o) {
    Entry& e = window_[o];
    if (e.scan.id == frame) {
      if (o >= 2) prepared_.reset();  // drawn from the predictions these replace
      e.predictions = std::move(predictions);
      return;
    }
  }
  // Not in the window: newer than its front (its scan has not come yet) is kept for a while.
  if (window_.empty() || frame.sequence != window_.front().scan.id.sequence ||
      frame.frame > window_.front().scan.id.frame) {
    early_.emplace_back(frame, std::move(predictions));
    while (early_.size() > static_cast<std::size_t>(builder_.options().tau)) early_.pop_front();
  }
}

}  // namespace pls4d::pipeline
