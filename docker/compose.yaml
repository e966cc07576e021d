# The four-process bench in containers (issue 7, docs/containers.md): a plant, two controllers and
# the supervisor, one image, the project's default network, the udp profile (no shared memory
# across containers). From the repository's root:
#   docker compose -f docker/compose.yaml up --build --exit-code-from supervisor   # or docker-compose
#   podman-compose -f docker/compose.yaml up --build --exit-code-from supervisor
# Each controller on its own network segment: add -f docker/compose.segments.yaml. Discovery through
# a Fast DDS discovery server instead of multicast: --profile discovery (COMPOSE_PROFILES=discovery).
# Environment: ARMLOOP_SCENARIO (a file name in supervisor/scenarios without .textproto; default
# payload), ARMLOOP_MODE (lockstep or freerun), ARMLOOP_DOMAIN (DDS domain, default 0),
# ARMLOOP_RUNS (the host folder for run directories, default ../runs), ARMLOOP_UID (who owns what
# the supervisor writes there, default 1000), ROS_DISCOVERY_SERVER (discovery-server:11811 with the
# discovery profile).
x-armloop: &armloop
  image: armloop:latest
  init: true
  user: "${ARMLOOP_UID:-1000}"
  environment:
    # Passed on only when set: unset means multicast discovery; discovery-server:11811 (with the
    # discovery profile) makes every process a client of that server (Fast DDS reads it).
    - ROS_DISCOVERY_SERVER
  healthcheck:
    # A status sample on the domain: DDS discovery works from this container.
    test: ["CMD", "armloop", "echo", "status", "--count", "1", "--duration-s", "5",
           "--profile", "udp", "--domain", "${ARMLOOP_DOMAIN:-0}"]
    interval: 15s
    timeout: 10s
    retries: 3

services:
  supervisor:
    <<: *armloop
    build:
      context: ..
      dockerfile: docker/Dockerfile
    command: ["armloop-supervisor",
              "/opt/armloop/share/armloop/scenarios/${ARMLOOP_SCENARIO:-payload}.textproto",
              "--mode", "${ARMLOOP_MODE:-lockstep}", "--out", "/runs/${ARMLOOP_SCENARIO:-payload}",
              "--no-figures", "--profile", "udp", "--domain", "${ARMLOOP_DOMAIN:-0}"]
    volumes:
      - "${ARMLOOP_RUNS:-../runs}:/runs"
  plant:
    <<: *armloop
    command: ["armloop-plant", "--profile", "udp", "--domain", "${ARMLOOP_DOMAIN:-0}"]
  controller-1:
    <<: *armloop
    command: ["armloop-controller", "--joint", "1", "--profile", "udp",
              "--domain", "${ARMLOOP_DOMAIN:-0}"]
  controller-2:
    <<: *armloop
    command: ["armloop-controller", "--joint", "2", "--profile", "udp",
              "--domain", "${ARMLOOP_DOMAIN:-0}"]
  # Only with the discovery profile. Server id 0 on port 11811, Fast DDS's defaults, which is what
  # ROS_DISCOVERY_SERVER=discovery-server:11811 names.
  discovery-server:
    image: armloop:latest
    init: true
    profiles: [discovery]
    command: ["fast-discovery-server", "-i", "0", "-l", "0.0.0.0", "-p", "11811"]
