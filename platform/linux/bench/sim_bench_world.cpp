#include "sim_bench_world.hpp"

namespace plat {

bool SimBenchWorld::init(const sim::Scenario& sc, std::string* err) {
  if (!world_.init(sc, err, true)) return false;
  pose_.reset(new sim::SimPoseSource(world_));
  imu_.reset(new sim::SimImuSource(world_));
  cam_.reset(new sim::SimCamera(world_));
  att_.reset(new sim::SimAttitudeSink(world_));
  motor_.reset(new sim::SimMotorSwitch(world_));
  return true;
}

}  // namespace plat
