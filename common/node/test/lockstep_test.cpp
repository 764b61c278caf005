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
