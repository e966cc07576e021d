# armloop in a container (issue 7, docs/containers.md). One image for every role: the command
# picks it (armloop-plant, armloop-controller --joint N, armloop-supervisor, the launcher armloop,
# or fast-discovery-server for compose's discovery profile). Build from the repository's root:
#   docker build -f docker/Dockerfile -t armloop .
# FROM debian:bookworm resolves to Debian's registry image, or to a local one imported from
# debootstrap where no registry is reachable (tests/containers/).

# --- build: Debian's packages and a release build of the services --------------------------------
FROM debian:bookworm AS build
ENV DEBIAN_FRONTEND=noninteractive
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends \
      cmake g++ make libfastrtps-dev libfastcdr-dev fastddsgen libeigen3-dev libprotobuf-dev \
      protobuf-compiler libspdlog-dev libcli11-dev libssl-dev libbenchmark-dev liborocos-kdl-dev \
      fastdds-tools \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
# What the build needs, piece by piece: a change to docs/, tests/, scripts/ or config/ keeps the
# compiled layers.
COPY CMakeLists.txt CMakePresets.json ./
COPY cmake cmake
COPY common common
COPY idl idl
COPY run_contract run_contract
COPY plant_service plant_service
COPY controller_service controller_service
COPY supervisor supervisor
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DARMLOOP_BUILD_TESTS=OFF \
      -DCMAKE_INSTALL_PREFIX=/opt/armloop > /dev/null \
 && cmake --build /build -j "$(nproc)" --target armloop armloop-supervisor armloop-plant \
      armloop-controller armloop-fault-injector \
 && mkdir -p /opt/armloop/bin /opt/armloop/share/armloop \
 && cp /build/supervisor/armloop /build/supervisor/armloop-supervisor \
      /build/plant_service/armloop-plant /build/controller_service/armloop-controller \
      /build/supervisor/armloop-fault-injector /opt/armloop/bin/ \
 && cp /usr/bin/fast-discovery-server /opt/armloop/bin/ \
 && cp -r supervisor/scenarios /opt/armloop/share/armloop/scenarios \
 && cp supervisor/plot_run.py supervisor/compare_runs.py /opt/armloop/share/armloop/

# --- runtime: the binaries, the scenarios and profiles, the runtime libraries ---------------------
FROM debian:bookworm
ENV DEBIAN_FRONTEND=noninteractive
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libprotobuf32 libspdlog1.10 libssl3 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --create-home --uid 1000 armloop \
 && mkdir -p /runs && chown armloop /runs
COPY --from=build /opt/armloop /opt/armloop
# The DDS profiles last: a change to them rebuilds nothing.
COPY config/dds /opt/armloop/share/armloop/dds
ENV PATH=/opt/armloop/bin:$PATH
USER armloop
WORKDIR /home/armloop
# No shared memory across containers: the udp profile (docs/interfaces.md).
CMD ["armloop", "--help"]
