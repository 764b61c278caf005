#include <gtest/gtest.h>

#include "slider/node/lockstep.h"

namespace slider::node {
namespace {

core::LockstepAck ack(const std::string& c, std::uint64_t step, std::vector<core::TopicCount> w, std::vector<core::TopicCount> t) {
  return core::LockstepAck{c, step, std::move(w), std::move(t)};
}

TEST(Lockstep, WaitsForEveryParticipantAndEveryReader) {
  LockstepCoordinator co({"sliding_map", "frontier"});
  dds::TopicSeqs sim;
  sim.written["lidar/points"] = 3;
  std::string why;
  EXPECT_FALSE(co.quiescent(0, sim, &why));
  EXPECT_NE(why.find("no ack"), std::string::npos);

  co.onAck(ack("sliding_map", 2, {{"map/update", 2}}, {{"lidar/points", 3}}));
  co.onAck(ack("frontier", 2, {}, {{"lidar/points", 3}, {"map/update", 1}}));
  EXPECT_FALSE(co.quiescent(2, sim, &why));
  EXPECT_NE(why.find("frontier to take map/update #2"), std::string::npos) << why;

  co.onAck(ack("frontier", 2, {}, {{"lidar/points", 3}, {"map/update", 2}}));
  EXPECT_TRUE(co.quiescent(2, sim));
  EXPECT_FALSE(co.quiescent(3, sim, &why));  // tick phase: step 3 not acked yet
  EXPECT_NE(why.find("acked step 2 < 3"), std::string::npos) << why;
}

TEST(Lockstep, OwnReadersCountToo) {
  LockstepCoordinator co({"planner"});
  dds::TopicSeqs sim;
  sim.taken["planning/trajectory"] = 4;
  co.onAck(ack("planner", 1, {{"planning/trajectory", 5}}, {}));
  EXPECT_FALSE(co.quiescent(1, sim));
  sim.taken["planning/trajectory"] = 5;
  EXPECT_TRUE(co.quiescent(1, sim));
}

TEST(Lockstep, LaggardsNameWhoBlocks) {
  LockstepCoordinator co({"sliding_map", "frontier", "planner"});
  dds::TopicSeqs sim;
  sim.written["lidar/points"] = 2;
  co.onAck(ack("sliding_map", 5, {{"map/update", 2}}, {{"lidar/points", 2}}));
  co.onAck(ack("frontier", 5, {}, {{"map/update", 1}}));
  EXPECT_EQ(co.laggards(5, sim), (std::vector<std::string>{"frontier", "planner"}));
}

TEST(Lockstep, DroppedParticipantNoLongerBlocksAndRejoins) {
  LockstepCoordinator co({"planner", "frontier"});
  dds::TopicSeqs sim;
  co.onAck(ack("planner", 4, {}, {}));
  EXPECT_FALSE(co.quiescent(4, sim));
  co.drop("frontier");
  EXPECT_TRUE(co.quiescent(4, sim));
  co.onAck(ack("frontier", 1, {}, {}));  // restarted
  EXPECT_FALSE(co.quiescent(4, sim));
  co.onAck(ack("stranger", 9, {}, {}));  // not a participant: ignored
  EXPECT_EQ(co.participants().size(), 2u);
}

}  // namespace
}  // namespace slider::node

namespace slider::node {
namespace {

TEST(DeliveryQueue, ReleasesUpToTheTicksSeqsInStampThenSubscriptionOrder) {
  DeliveryQueue q;
  std::vector<std::string> ran;
  auto add = [&](const char* topic, std::size_t order, std::uint32_t seq, std::int64_t stamp) {
    q.defer(topic, order, seq, stamp, [&ran, topic, seq] { ran.push_back(std::string(topic) + "#" + std::to_string(seq)); });
  };
  // Arrival order differs from the wanted order: frontier deltas before the map update.
  add("frontier/clusters", 2, 7, 100);
  add("map/update", 1, 4, 100);
  add("odom", 0, 9, 80);
  add("map/update", 1, 5, 120);  // written after the tick was decided: held
  EXPECT_EQ(q.held(), 4u);
  EXPECT_EQ(q.release({{"map/update", 4}, {"frontier/clusters", 7}, {"odom", 9}}), 3u);
  EXPECT_EQ(ran, (std::vector<std::string>{"odom#9", "map/update#4", "frontier/clusters#7"}));
  EXPECT_EQ(q.held(), 1u);
  ran.clear();
  EXPECT_EQ(q.release({{"map/update", 4}}), 0u);  // still beyond the watermark
  EXPECT_EQ(q.release({{"map/update", 5}}), 1u);
  EXPECT_EQ(ran, (std::vector<std::string>{"map/update#5"}));
}

TEST(DeliveryQueue, KeepsEachTopicsOwnOrderAndReleasesUnlistedTopics) {
  DeliveryQueue q;
  std::vector<int> ran;
  // One writer whose stamps go backwards: its order is kept.
  q.defer("viewpoint/clusters", 0, 1, 200, [&] { ran.push_back(1); });
  q.defer("viewpoint/clusters", 0, 2, 150, [&] { ran.push_back(2); });
  q.defer("planning/trajectory", 1, 3, 160, [&] { ran.push_back(3); });  // not in the tick: released
  EXPECT_EQ(q.release({{"viewpoint/clusters", 2}}), 3u);
  EXPECT_EQ(ran, (std::vector<int>{3, 1, 2}));
}

TEST(DeliveryQueue, ReleaseAllRunsEverythingAndCallbacksMayDeferMore) {
  DeliveryQueue q;
  int ran = 0;
  q.defer("odom", 0, 1, 10, [&] {
    ++ran;
    q.defer("odom", 0, 2, 20, [&] { ++ran; });
  });
  EXPECT_EQ(q.releaseAll(), 1u);
  EXPECT_EQ(ran, 1);
  EXPECT_EQ(q.held(), 1u);
  EXPECT_EQ(q.releaseAll(), 1u);
  EXPECT_EQ(ran, 2);
}

TEST(Lockstep, ReleasedIsTheLastWrittenSeqPerTopic) {
  LockstepCoordinator co({"sliding_map", "frontier"});
  dds::TopicSeqs sim;
  sim.written["lidar/points"] = 3;
  sim.written["odom"] = 11;
  co.onAck({"sliding_map", 2, {{"map/update", 2}}, {}});
  co.onAck({"frontier", 2, {{"frontier/clusters", 6}}, {}});
  const auto r = co.released(sim);
  EXPECT_EQ(r, (std::vector<core::TopicCount>{{"frontier/clusters", 6}, {"lidar/points", 3}, {"map/update", 2}, {"odom", 11}}));
}

}  // namespace
}  // namespace slider::node

namespace slider::node {
namespace {

// A participant restarted mid-run cannot take the volatile samples written before it came
// back; it must not stall the simulation for them, but must take every new one.
TEST(Lockstep, RestartedParticipantIsNotWaitedForOnSamplesWrittenBeforeItCameBack) {
  LockstepCoordinator co({"sliding_map"});
  dds::TopicSeqs sim;
  sim.written["lidar/points"] = 413;
  co.onAck({"sliding_map", 50, {{"map/update", 413}}, {{"lidar/points", 413}}});
  EXPECT_TRUE(co.quiescent(50, sim));
  // Killed and restarted before the simulator dropped it: counts start over.
  co.onAck({"sliding_map", 50, {}, {{"lidar/points", 0}}});
  std::string why;
  EXPECT_TRUE(co.quiescent(50, sim, &why)) << why;
  sim.written["lidar/points"] = 414;  // a new scan: this one must be taken
  EXPECT_FALSE(co.quiescent(50, sim, &why));
  EXPECT_NE(why.find("sliding_map to take lidar/points #414"), std::string::npos) << why;
  co.onAck({"sliding_map", 51, {{"map/update", 1}}, {{"lidar/points", 414}}});
  EXPECT_TRUE(co.quiescent(51, sim));
}

TEST(Lockstep, DroppedParticipantRejoinsWithAFloorButAFreshStartWaits) {
  {
    LockstepCoordinator co({"frontier"});
    dds::TopicSeqs sim;
    sim.written["lidar/points"] = 20;
    co.onAck({"frontier", 9, {}, {{"lidar/points", 20}}});
    co.drop("frontier");
    co.onAck({"frontier", 9, {}, {{"lidar/points", 0}}});  // the restarted process
    EXPECT_TRUE(co.quiescent(9, sim));
    EXPECT_TRUE(co.laggards(9, sim).empty());
  }
  {
    // Initial join: a participant that has not taken the first scan yet is waited for.
    LockstepCoordinator co({"frontier"});
    dds::TopicSeqs sim;
    co.onAck({"frontier", 0, {}, {{"lidar/points", 0}}});
    sim.written["lidar/points"] = 1;
    EXPECT_FALSE(co.quiescent(0, sim));
  }
}

}  // namespace
}  // namespace slider::node
