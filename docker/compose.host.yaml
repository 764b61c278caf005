# Override for machines without bridge networking (dockerd --bridge=none, e.g. the project's
# development machines): every container shares the host's network stack and DDS runs on
# loopback only (config/dds/loopback.xml), exactly as launch_scripts/run_sim.sh does.
#   docker-compose -f docker/compose.yaml -f docker/compose.host.yaml up
# Pick a private SLIDER_DOMAIN: other DDS users on the same host see the same loopback.
version: "3.8"

x-host: &host
  network_mode: host
  environment:
    CYCLONEDDS_URI: ${SLIDER_CYCLONEDDS_URI:-file:///opt/slider/config/dds/loopback.xml}

services:
  sim:
    <<: *host
    build:
      context: ..
      dockerfile: docker/Dockerfile
      network: host
  sliding_map: *host
  frontier: *host
  viewpoint: *host
  topology: *host
  planner: *host
  perception: *host
  ground_station: *host
