# pls4d services image, multi-stage. Build from the repository root with scripts/container build
# (podman; it makes the debian:bookworm base from Debian's packages when no registry is reachable),
# or: docker build -f docker/Dockerfile -t pls4d .
# The build stage installs scripts/packages.txt with scripts/setup (compilers, -dev packages); the
# runtime stage installs only docker/runtime-packages.txt, the shared libraries the binaries load
# (docker/README.md; checked against the binaries by docker/check-runtime-packages).
FROM debian:bookworm AS build
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src
# Only the package list and its installer: this layer (3 GB of packages) is rebuilt only when
# they change, not on every source change.
COPY scripts/setup scripts/packages.txt scripts/
# ccache: rebuilds after a source change compile only what changed (its cache is a build cache
# mount, so it never enters an image). It serves the image build alone, hence not in packages.txt.
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends ca-certificates ccache > /dev/null \
 && scripts/setup && rm -rf /var/lib/apt/lists/*
COPY . .
RUN --mount=type=cache,target=/root/.ccache \
    cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DPLS4D_BUILD_TESTS=OFF -DPLS4D_BUILD_BENCHMARKS=OFF \
      -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
 && cmake --build /build --target pls4d pls4d-network pls4d-pcl scan_ingest ego_align volume_sampler inference tracker \
      metrics_sink public_output \
 && mkdir -p /opt/pls4d/bin \
 && for s in scan_ingest ego_align volume_sampler inference tracker metrics_sink public_output; do \
      cp /build/services/$s/$s /opt/pls4d/bin/; done \
 && cp /build/services/pls4d/pls4d /build/services/pls4d/pls4d-network /build/services/pls4d/pls4d-pcl /opt/pls4d/bin/

FROM debian:bookworm AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY docker/runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends $(grep -vE '^\s*(#|$)' /tmp/runtime-packages.txt) > /dev/null \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /tmp/runtime-packages.txt
COPY --from=build /opt/pls4d/bin/ /opt/pls4d/bin/
# config/ includes the shipped model (config/model/cpu_small_remission.pt, named by config/pipeline.yaml).
COPY config/ /opt/pls4d/config/
# The compose file mounts its own config folder over this one.
ENV PATH=/opt/pls4d/bin:$PATH \
    PLS4D_CONFIG_DIR=/opt/pls4d/config \
    CYCLONEDDS_URI=file:///opt/pls4d/config/cyclonedds.xml
WORKDIR /work
CMD ["pls4d", "--help"]
