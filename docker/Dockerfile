# SLIDER-DDS images, multi-stage:
#   builder  Debian 12 + the build dependencies (scripts/install_deps.sh), builds the release preset
#   runtime  Debian 12 + only the shared libraries the binaries link (found with ldd + dpkg -S
#            in the builder), the binaries, config/ and launch_scripts/
# Build from the repository root (context = repository, without build/ and runs/):
#   DOCKER_BUILDKIT=0 docker build -f docker/Dockerfile -t slider-dds:latest .
# Build arguments:
#   BASE           base image (default local/debian:bookworm: made with debootstrap + docker import,
#                  scripts/compose_test.sh does it; on a host with a registry: debian:bookworm)
#   JOBS           parallel compile jobs (default 2)
#   BUILD_TESTS    ON/OFF: also build tests and tools such as slider_dds_probe (default OFF)
#   BUILD_TARGETS  cmake targets to build (default: all)
#   GIT_COMMIT     the commit the run reports name (SLIDER_GIT_COMMIT; default unknown: no .git in the context)
ARG BASE=local/debian:bookworm

FROM ${BASE} AS builder
ARG JOBS=2
ARG BUILD_TESTS=OFF
ARG BUILD_TARGETS=all
ENV DEBIAN_FRONTEND=noninteractive
COPY scripts/install_deps.sh /src/scripts/install_deps.sh
RUN bash /src/scripts/install_deps.sh && rm -rf /var/lib/apt/lists/*
COPY . /src
WORKDIR /src
RUN cmake --preset release -DSLIDER_BUILD_TESTS=${BUILD_TESTS} -DSLIDER_BUILD_BENCH=OFF >/dev/null \
 && cmake --build --preset release -j ${JOBS} --target ${BUILD_TARGETS} \
 && mkdir -p /out/bin \
 && find build/release/bin -maxdepth 1 -type f -name 'slider_*' -perm -u+x -exec cp {} /out/bin/ \; \
 && ls /out/bin
# The Debian packages that own every shared library the binaries need (usrmerge: try both
# /usr/lib/... and /lib/...; alternatives such as libblas.so.3: the resolved path), minus the
# -dev packages.
RUN for f in $(ldd /out/bin/* | awk '/=> \// { print $3 }' | sort -u); do \
      g=$(readlink -f "$f"); \
      dpkg -S "$f" 2>/dev/null || dpkg -S "${f#/usr}" 2>/dev/null || dpkg -S "/usr$f" 2>/dev/null \
        || dpkg -S "$g" 2>/dev/null || dpkg -S "${g#/usr}" 2>/dev/null \
        || { echo "no package owns $f" >&2; exit 1; }; \
    done | cut -d: -f1 | sort -u | grep -v -- '-dev$' >/out/runtime-packages.txt \
 && cat /out/runtime-packages.txt

FROM ${BASE} AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY --from=builder /out/runtime-packages.txt /opt/slider/runtime-packages.txt
# libddsc0debian carries the DDS Security plugins (dlopen'ed, not in ldd); iproute2/procps for
# the launch scripts and process statistics.
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends $(cat /opt/slider/runtime-packages.txt) libddsc0debian iproute2 procps \
 && rm -rf /var/lib/apt/lists/*
COPY --from=builder /out/bin /opt/slider/build/release/bin
COPY config /opt/slider/config
COPY launch_scripts /opt/slider/launch_scripts
COPY docker/cyclonedds /opt/slider/docker/cyclonedds
# Last, so that a new commit does not invalidate the package layers above.
ARG GIT_COMMIT=unknown
ENV PATH=/opt/slider/build/release/bin:$PATH \
    SLIDER_GIT_COMMIT=${GIT_COMMIT} \
    SLIDER_CONFIG_DIR=/opt/slider/config \
    SLIDER_BIN_DIR=/opt/slider/build/release/bin \
    CYCLONEDDS_URI=file:///opt/slider/config/dds/loopback.xml
WORKDIR /opt/slider
VOLUME /runs
CMD ["slider_ground_station", "--help"]
