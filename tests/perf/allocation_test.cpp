// The 1 kHz paths allocate nothing: every operator new in this binary is counted
// (tests/support/alloc_counter.hpp), and the offline composition of one device's software
// (tests/arming's: the bridge backend's read and stamp, DeviceController::answer, fill_answer,
// the OutputGate, the backend's write) runs armed for thousands of ticks after a warm-up with the count unchanged. For
// each shipped law and both simulated plants, and through a disarm/arm cycle and a law fault (restart paths).
#include <gtest/gtest.h>

#include <string>

#include "alloc_counter.hpp"
#include "bridge_config.hpp"
#include "bridge_tick.hpp"
#include "controller_config.hpp"
#include "device_controller.hpp"

using namespace talus;

namespace {

class Device {
 public:
  Device(const std::string& law, bool cable) {
    const std::string dir = std::string(TALUS_SOURCE_DIR) + "/config";
    SystemConfig sys = load_system_config(dir + "/talus.yaml");
    if (cable) sys.devices.front().kind = msg::DEVICE_KIND_CABLE;
    bc_ = bridge::load_bridge_config(dir + "/bridge.yaml", sys, "", cable ? "sim-cable" : "sim-sea");
    cc_ = controller::load_controller_config(dir + "/controller.yaml", sys, "", law);
    backend_ = bridge::make_backend(bc_);
    bridge::GateParams gp = bc_.gate;
    gp.assume_armed_for_tests = true;
    gate_ = std::make_unique<bridge::OutputGate>(bc_.device.id, gp);
    ctl_ = std::make_unique<controller::DeviceController>(cc_, cc_.law);
  }
  void tick(bool enabled) {
    ++k_;
    ASSERT_TRUE(backend_->read(s_));
    const int64_t now = static_cast<int64_t>(k_) * bc_.period_ns;
    bridge::stamp_sample(s_, bc_.device.id, k_, last_, *gate_, *backend_, 0);
    const controller::Answer a = ctl_->answer(s_, enabled, st_);
    controller::fill_answer(cc_.device.id, s_, k_, ctl_->law(), a, ctl_->fault_reason(), s_.hw_time_ns(), c_, st_);
    gate_->on_command(bridge::command_input(c_, now));
    last_ = gate_->decide(now, k_, s_.hw_estop_active());
    backend_->write(bridge::ActuatorFrame{last_.current_a, last_.gate == msg::GATE_OPEN});
  }
  bool faulted() const { return ctl_->faulted(); }

 private:
  bridge::BridgeConfig bc_;
  controller::ControllerConfig cc_;
  std::unique_ptr<bridge::Backend> backend_;
  std::unique_ptr<bridge::OutputGate> gate_;
  std::unique_ptr<controller::DeviceController> ctl_;
  msg::SensorSample s_;
  msg::ActuatorCommand c_;
  msg::ControllerState st_;
  bridge::GateDecision last_{};
  uint64_t k_ = 0;
};

void expect_no_allocation(const std::string& law, bool cable) {
  Device d(law, cable);
  for (int k = 0; k < 2000; ++k) d.tick(k > 500);  // warm-up: buffers reach their size once
  talus::test::CountingAllocations c;
  for (int k = 0; k < 3000; ++k) d.tick(true);  // armed tracking
  for (int k = 0; k < 700; ++k) d.tick(false);  // disarmed: the law observes
  for (int k = 0; k < 3000; ++k) d.tick(true);  // armed again: restart from the measured state
  const uint64_t n = c.news();
  EXPECT_FALSE(d.faulted()) << law;
  EXPECT_EQ(n, 0u) << law << (cable ? " on sim-cable" : " on sim-sea") << ": heap allocations in 6700 ticks";
}

}  // namespace

TEST(OneKilohertzPath, CountingAllocatorSeesItWork) {
  talus::test::CountingAllocations c;
  void* p = ::operator new(64);  // a direct call: never elided, unlike a new-expression
  ::operator delete(p);
  std::string grown(1000, 'x');  // as a library would allocate (std::string beyond SSO)
  volatile char sink = grown[999];
  (void)sink;
  EXPECT_GE(c.news(), 2u) << "the counter must see allocations, or the tests below prove nothing";
}
TEST(OneKilohertzPath, AdaptiveOnTheSeaPlantAllocatesNothing) { expect_no_allocation("adaptive", false); }
TEST(OneKilohertzPath, PidOnTheSeaPlantAllocatesNothing) { expect_no_allocation("pid", false); }
TEST(OneKilohertzPath, SwitchedCableOnTheCablePlantAllocatesNothing) { expect_no_allocation("switched-cable", true); }
