# pls4d services image. Build from the repository root:
#   docker build -f docker/Dockerfile -t pls4d .
# The build stage installs scripts/packages.txt with scripts/setup (compilers, -dev packages); the
# runtime stage installs only docker/runtime-packages.txt, the shared libraries the binaries load
# (docker/README.md; checked against the binaries by docker/check-runtime-packages).
FROM debian:12 AS build
ENV DEBIAN_FRONTEND=noninteractive
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends ca-certificates && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY scripts/ scripts/
RUN scripts/setup && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DPLS4D_BUILD_TESTS=OFF -DPLS4D_BUILD_BENCHMARKS=OFF \
 && cmake --build /build --target pls4d pls4d-network pls4d-pcl scan_ingest ego_align volume_sampler inference tracker \
      metrics_sink public_output \
 && mkdir -p /opt/pls4d/bin \
 && for s in scan_ingest ego_align volume_sampler inference tracker metrics_sink public_output; do \
      cp /build/services/$s/$s /opt/pls4d/bin/; done \
 && cp /build/services/pls4d/pls4d /build/services/pls4d/pls4d-network /build/services/pls4d/pls4d-pcl /opt/pls4d/bin/

FROM debian:12 AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY docker/runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends $(grep -vE '^\s*(#|$)' /tmp/runtime-packages.txt) \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt
COPY --from=build /opt/pls4d/bin/ /opt/pls4d/bin/
# config/ includes the shipped model (config/model/cpu_small.pt, named by config/pipeline.yaml).
COPY config/ /opt/pls4d/config/
# The compose file mounts its own config folder over this one.
ENV PATH=/opt/pls4d/bin:$PATH \
    PLS4D_CONFIG_DIR=/opt/pls4d/config \
    CYCLONEDDS_URI=file:///opt/pls4d/config/cyclonedds.xml
WORKDIR /work
CMD ["pls4d", "--help"]
