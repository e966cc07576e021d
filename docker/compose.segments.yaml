# On top of compose.yaml: each controller on its own network segment, with the plant and the
# supervisor on both, so that the controllers cannot reach each other at all (the decentralized
# scheme needs nothing from another joint; DDS does not route between segments).
#   docker compose -f docker/compose.yaml -f docker/compose.segments.yaml up --exit-code-from supervisor
services:
  supervisor:
    networks: [joint-1, joint-2]
  plant:
    networks: [joint-1, joint-2]
  controller-1:
    networks: [joint-1]
  controller-2:
    networks: [joint-2]
networks:
  joint-1: {}
  joint-2: {}
