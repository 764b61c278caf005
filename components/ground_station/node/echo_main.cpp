// slider_echo: prints a one-line summary of every sample on the chosen topics, to see what
// a running system is doing without the ground station's report.
//   slider_echo --domain 147 planning/status frontier/clusters diag/stats
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <set>

#include "slider/dds/executor.h"
#include "slider/dds/reader.h"
#include "slider/ground_station/health_monitor.h"
#include "slider/msg/topics.h"

using namespace slider;
namespace t = slider::msg::topics;

namespace {
double sec(core::TimeNs t) { return core::toSec(t); }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"slider_echo: one-line summaries of SLIDER-DDS topics"};
  std::uint32_t domain = 0;
  if (const char* d = std::getenv("SLIDER_DOMAIN")) domain = static_cast<std::uint32_t>(std::strtoul(d, nullptr, 10));
  std::vector<std::string> topics;
  app.add_option("--domain", domain, "DDS domain id (default $SLIDER_DOMAIN or 0)");
  app.add_option("topics", topics,
                 "topics: planning/status planning/trajectory frontier/clusters viewpoint/clusters topology/graph "
                 "map/update targets/detections sim/truth diag/stats mission/command odom")
      ->required();
  CLI11_PARSE(app, argc, argv);
  try {
    dds::Participant p(domain, dds::QosOptions{true});
    dds::Executor ex(p);
    std::vector<std::shared_ptr<dds::ReaderBase>> readers;
    auto add = [&](auto reader) { ex.add(*reader); readers.push_back(reader); };
    std::set<std::string> want(topics.begin(), topics.end());
    auto on = [&](const char* name) { return want.erase(name) > 0; };
    if (on(t::PlanningStatus::kName))
      add(std::make_shared<dds::Reader<t::PlanningStatus>>(p, [](core::PlannerStatus&& s) {
        std::cout << "planning/status t=" << sec(s.stamp_ns) << " state=" << core::plannerStateName(s.state) << " goal=" << s.has_goal << " ("
                  << s.goal_w.transpose() << ") tour=" << s.tour.size() << " fcs=" << s.remaining_frontier_clusters
                  << " replans=" << s.replans << " failed=" << s.failed_replans << " detail='" << s.detail << "'" << std::endl;
      }));
    if (on(t::PlanningTrajectory::kName))
      add(std::make_shared<dds::Reader<t::PlanningTrajectory>>(p, [](core::Trajectory&& s) {
        std::cout << "planning/trajectory id=" << s.id << " start=" << sec(s.start_time_ns) << " pieces=" << s.pieces.size()
                  << " duration=" << s.duration() << "s" << std::endl;
      }));
    if (on(t::FrontierClusters::kName))
      add(std::make_shared<dds::Reader<t::FrontierClusters>>(p, [](core::FrontierClusterDelta&& d) {
        std::cout << "frontier/clusters t=" << sec(d.stamp_ns) << " v=" << d.version << " changed=" << d.changed.size()
                  << " removed=" << d.removed.size() << " total=" << d.total_clusters << (d.full_state ? " FULL" : "") << std::endl;
      }));
    if (on(t::ViewpointClusters::kName))
      add(std::make_shared<dds::Reader<t::ViewpointClusters>>(p, [](core::ViewpointClusterSet&& s) {
        std::size_t vps = 0;
        for (const auto& c : s.clusters) vps += c.viewpoints.size();
        std::cout << "viewpoint/clusters t=" << sec(s.stamp_ns) << " v=" << s.version << " vcs=" << s.clusters.size() << " viewpoints=" << vps
                  << std::endl;
      }));
    if (on(t::TopologyGraph::kName))
      add(std::make_shared<dds::Reader<t::TopologyGraph>>(p, [](core::TopoGraph&& g) {
        std::cout << "topology/graph t=" << sec(g.stamp_ns) << " v=" << g.version << " nodes=" << g.nodes.size() << " edges=" << g.edges.size()
                  << std::endl;
      }));
    if (on(t::MapUpdates::kName))
      add(std::make_shared<dds::Reader<t::MapUpdates>>(p, [](core::MapUpdate&& u) {
        std::cout << "map/update t=" << sec(u.stamp_ns) << " seq=" << u.seq << (u.keyframe ? " KEY" : "") << " +" << u.occupied_added.size() / 3
                  << " -" << u.occupied_removed.size() / 3 << " centre=" << u.window_center_i.transpose() << std::endl;
      }));
    if (on(t::TargetDetections::kName))
      add(std::make_shared<dds::Reader<t::TargetDetections>>(p, [](core::TargetList&& l) {
        std::cout << "targets/detections t=" << sec(l.stamp_ns) << " n=" << l.targets.size() << " ids:";
        for (const auto& x : l.targets) std::cout << " " << x.tag_id;
        std::cout << std::endl;
      }));
    if (on(t::SimTruth::kName))
      add(std::make_shared<dds::Reader<t::SimTruth>>(p, [](core::GroundTruth&& g) {
        int seen = 0;
        for (const auto& x : g.targets) seen += x.seen;
        std::cout << "sim/truth t=" << sec(g.stamp_ns) << " seen=" << seen << "/" << g.targets.size() << " coverage=" << g.coverage
                  << " collisions=" << g.collisions << " dist=" << g.distance_m << std::endl;
      }));
    if (on(t::DiagStats::kName))
      add(std::make_shared<dds::Reader<t::DiagStats>>(p, [](core::ComponentStats&& s) {
        std::cout << "diag/stats " << s.component << " t=" << sec(s.stamp_ns) << " pid=" << s.pid
                  << " state=" << ground_station::toString(s.state) << " cpu=" << s.cpu_percent << "% rss=" << s.rss_bytes / 1000000 << "MB";
        for (const auto& st : s.stages) std::cout << " " << st.name << "=" << st.mean_ms << "/" << st.p95_ms << "ms(n" << st.count << ")";
        for (const auto& c : s.counters) std::cout << " " << c.name << "=" << c.value;
        std::cout << std::endl;
      }));
    if (on(t::MissionCommands::kName))
      add(std::make_shared<dds::Reader<t::MissionCommands>>(p, [](core::MissionCommand&& c) {
        std::cout << "mission/command " << static_cast<int>(c.command) << " by " << c.issuer << ": " << c.reason << std::endl;
      }));
    if (on(t::Odom::kName))
      add(std::make_shared<dds::Reader<t::Odom>>(p, [](core::Odometry&& o) {
        std::cout << "odom t=" << sec(o.stamp_ns) << " p=" << o.pose_w.position.transpose() << " v=" << o.velocity_w.norm() << std::endl;
      }));
    for (const auto& w : want) std::cerr << "slider_echo: unknown topic '" << w << "' (ignored)" << std::endl;
    // Silence is what a wrong domain or DDS profile looks like (a run's components use its
    // CYCLONEDDS_URI; without it this process joins another transport): say so once.
    const auto start = std::chrono::steady_clock::now();
    bool told = false;
    for (;;) {
      ex.spinOnce(DDS_MSECS(100));
      if (told || std::chrono::steady_clock::now() - start < std::chrono::seconds(5)) continue;
      told = true;
      std::uint64_t n = 0;
      for (const auto& r : readers) n += r->received();
      if (n == 0) {
        const char* uri = std::getenv("CYCLONEDDS_URI");
        std::cerr << "slider_echo: nothing received in 5 s on domain " << domain << " (CYCLONEDDS_URI="
                  << (uri != nullptr ? uri : "unset") << "); use the run's domain and DDS profile, e.g. "
                  << "CYCLONEDDS_URI=file://$PWD/config/dds/loopback.xml for launch_scripts/run_sim.sh" << std::endl;
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "slider_echo: error: " << e.what() << std::endl;
    return 2;
  }
}
