# SLIDER-DDS as containers: one service per component, the simulator and the ground station
# included, on a private bridge network (normal Docker host). On a machine without bridge
# networking add the host-network override:
#   docker-compose -f docker/compose.yaml -f docker/compose.host.yaml up
# Build the image first (from the repository root):
#   DOCKER_BUILDKIT=0 docker build -f docker/Dockerfile -t slider-dds:latest .
# Variables (all optional):
#   SLIDER_IMAGE (slider-dds:latest)   SLIDER_DOMAIN (0)     SLIDER_RUN_ID (compose)
#   SLIDER_WORLD (forest)   SLIDER_SEED (1)   SLIDER_TARGET_SEED (7)   SLIDER_TIME_LIMIT_S (1800)
#   SLIDER_END_ON_ALL_TARGETS (false): true ends the mission when every target is found
#   SLIDER_RUNS: run-report volume: a named volume (default "runs") or a host directory
#   SLIDER_CYCLONEDDS_URI: Cyclone config (default the bridge profile in the image)
# Supervision: restart: on-failure restarts a component that crashes or is killed (non-zero
# exit), as lib.sh's supervisor does; exit 0 (mission END) ends it for good. The run is over
# when ground_station exits (report in <runs>/<SLIDER_RUN_ID>/).
version: "3.8"

x-component: &component
  image: ${SLIDER_IMAGE:-slider-dds:latest}
  restart: on-failure:20
  environment: &env
    SLIDER_DOMAIN: ${SLIDER_DOMAIN:-0}
    CYCLONEDDS_URI: ${SLIDER_CYCLONEDDS_URI:-file:///opt/slider/docker/cyclonedds/bridge.xml}
    SLIDER_CONFIG_DIR: /opt/slider/config

services:
  sim:
    <<: *component
    build:
      context: ..
      dockerfile: docker/Dockerfile
    command:
      - slider_sim
      - --clock
      - sim
      - --lockstep
      - --set
      - sim.clock.mode=lockstep
      - --set
      - sim.world.kind=${SLIDER_WORLD:-forest}
      - --set
      - sim.world.seed=${SLIDER_SEED:-1}
      - --set
      - sim.targets.seed=${SLIDER_TARGET_SEED:-7}
      - --set
      - sim.lockstep.participants=[sliding_map,frontier,viewpoint,topology,planner,perception]
  sliding_map:
    <<: *component
    command: [slider_sliding_map, --clock, sim, --lockstep]
  frontier:
    <<: *component
    command: [slider_frontier, --clock, sim, --lockstep]
  viewpoint:
    <<: *component
    command: [slider_viewpoint, --clock, sim, --lockstep]
  topology:
    <<: *component
    command: [slider_topology, --clock, sim, --lockstep]
  planner:
    <<: *component
    command: [slider_planner, --clock, sim, --lockstep]
  perception:
    <<: *component
    command: [slider_perception, --clock, sim, --lockstep]
  ground_station:
    <<: *component
    command:
      - slider_ground_station
      - --clock
      - sim
      - --set
      - ground_station.run_dir=/runs/${SLIDER_RUN_ID:-compose}
      - --set
      - ground_station.run_label=slider
      - --set
      - ground_station.scene=${SLIDER_WORLD:-forest}
      - --set
      - ground_station.mission.time_limit_s=${SLIDER_TIME_LIMIT_S:-1800}
      - --set
      - ground_station.mission.end_on_all_targets_found=${SLIDER_END_ON_ALL_TARGETS:-false}
      - --set    # lockstep: diag/stats come once per second of sim time (as run_sim.sh sets it)
      - ground_station.health.lost_timeout_s=10
    volumes:
      - ${SLIDER_RUNS:-runs}:/runs

volumes:
  runs:
