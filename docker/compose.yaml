# The four-process bench in containers (issue 7): a plant, two controllers and the supervisor,
# one image, one network, the udp profile (no shared memory across containers). From the
# repository's root:
#   docker compose -f docker/compose.yaml up --build --exit-code-from supervisor
# Environment: ARMLOOP_SCENARIO (a file name in supervisor/scenarios without .textproto; default
# payload), ARMLOOP_MODE (lockstep or freerun), ARMLOOP_DOMAIN (DDS domain, default 0),
# ARMLOOP_RUNS (the host folder for run directories, default ../runs), ARMLOOP_UID (who owns what
# the supervisor writes there, default 1000).
x-armloop: &armloop
  image: armloop:latest
  init: true
  networks: [bench]
  user: "${ARMLOOP_UID:-1000}"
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

networks:
  bench: {}
