#pragma once
// The message types every template of the library is instantiated for.
#define PLS4D_TRANSPORT_FOR_EACH_MESSAGE(X) \
  X(RawScan)                                \
  X(ScanPose)                               \
  X(GroundTruthLabels)                      \
  X(Volume4D)                               \
  X(NetworkOutput)                          \
  X(LabelledScan)                           \
  X(ScanFeedback)                           \
  X(MetricsReport)                          \
  X(StageTiming)                            \
  X(ServiceStatus)                          \
  X(PointCloud2)                            \
  X(InstanceArray)
