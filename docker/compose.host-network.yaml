# On top of compose.yaml: every container on the host's network (no container network), as for a
# bench spread over machines: start the services you want on this host, and the others with the
# same image on the other hosts (docs/containers.md). DDS then sees the hosts' own addresses,
# which are reachable from the other machines; a container network's addresses are not.
#   docker compose -f docker/compose.yaml -f docker/compose.host-network.yaml up plant supervisor controller-1
services:
  supervisor:
    network_mode: host
  plant:
    network_mode: host
  controller-1:
    network_mode: host
  controller-2:
    network_mode: host
  discovery-server:
    network_mode: host
