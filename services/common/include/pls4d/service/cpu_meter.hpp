#pragma once
// CpuMeter: the process's CPU time per frame (all its threads: the stage's own and DDS's),
// counted from the first frame on so that start-up (library loading, discovery) is left out.
// Each service's closing log line gives it; scripts/bench_pipeline adds the services up to show
// where the two cores go.
namespace pls4d::service {

class CpuMeter {
 public:
  // Call once per frame, when it is done.
  void frame();
  // CPU milliseconds per frame between the first frame and the last (0 before the second).
  double msPerFrame() const;
  // CPU milliseconds this process has used so far.
  static double processMs();

 private:
  double first_ms_ = 0.0, last_ms_ = 0.0;
  long frames_ = 0;
};

}  // namespace pls4d::service
