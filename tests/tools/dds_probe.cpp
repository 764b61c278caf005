// slider_dds_probe: a small real component used by the DDS component tests. It exercises the
// node skeleton end to end (config, executor, typed readers/writers, stats, shutdown).
//   probe.mode: pub_odom | sub_odom | pub_status | sub_status | pub_bad | sub_stats
#include <cmath>
#include <fstream>
#include <limits>

#include "slider/node/context.h"

namespace {

using namespace slider;

class Probe {
 public:
  explicit Probe(node::Context& ctx) : ctx_(ctx) {
    auto c = ctx.config();
    c.getChoice("mode", mode_, {"pub_odom", "sub_odom", "pub_status", "sub_status", "pub_bad", "sub_stats"});
    c.get("count", count_, {0, 1000000});
    c.get("period_s", period_s_, {0.001, 10.0}, "s");
    c.get("out_file", out_file_);
    if (mode_.rfind("sub", 0) == 0) {
      if (out_file_.empty()) c.fail("out_file", "required for sub_* modes");
      out_.open(out_file_);
      if (!out_) c.fail("out_file", "cannot open '" + out_file_ + "'");
    }
    if (mode_ == "pub_odom" || mode_ == "pub_bad") {
      odom_ = &ctx.advertise<msg::topics::Odom>();
      targets_ = &ctx.advertise<msg::topics::TargetDetections>();
      ctx.every(period_s_, [this](node::TimeNs now) { publish(now); });
    } else if (mode_ == "pub_status") {
      auto& w = ctx.advertise<msg::topics::PlanningStatus>();
      core::PlannerStatus s;
      s.state = core::PlannerState::kExploring;
      s.detail = "probe status";
      s.tour = {1, 2, 3};
      w.write(s);
    } else if (mode_ == "sub_odom") {
      ctx.subscribe<msg::topics::Odom>([this](core::Odometry&& o) {
        out_ << "odom " << o.seq << " " << o.pose_w.position.x() << std::endl;
      });
    } else if (mode_ == "sub_status") {
      ctx.subscribe<msg::topics::PlanningStatus>([this](core::PlannerStatus&& s) {
        out_ << "status " << static_cast<int>(s.state) << " " << s.detail << " " << s.tour.size() << std::endl;
      });
    } else if (mode_ == "sub_stats") {
      ctx.subscribe<msg::topics::DiagStats>([this](core::ComponentStats&& s) {
        out_ << "stats " << s.component << " state " << static_cast<int>(s.state) << " rss " << s.rss_bytes;
        for (const auto& k : s.counters) out_ << " " << k.name << "=" << k.value;
        out_ << std::endl;
      });
    }
  }

 private:
  void publish(node::TimeNs now) {
    if (sent_ >= count_) return;
    ++sent_;
    core::Odometry o;
    o.stamp_ns = now;
    o.pose_w.position.x() = static_cast<double>(sent_);
    if (mode_ == "pub_bad" && sent_ % 2 == 0) {
      o.pose_w.position.y() = std::numeric_limits<double>::quiet_NaN();  // must be dropped
      core::TargetList tl;                                               // over-long: dropped
      tl.targets.resize(10001);
      targets_->write(tl);
    }
    odom_->write(o);
  }

  node::Context& ctx_;
  std::string mode_ = "pub_odom";
  int count_ = 10;
  double period_s_ = 0.05;
  std::string out_file_;
  std::ofstream out_;
  int sent_ = 0;
  dds::Writer<msg::topics::Odom>* odom_ = nullptr;
  dds::Writer<msg::topics::TargetDetections>* targets_ = nullptr;
};

}  // namespace

int main(int argc, char** argv) { return slider::node::run<Probe>(argc, argv, "probe"); }
