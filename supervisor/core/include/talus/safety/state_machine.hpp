#pragma once
// The supervisor's state machine (docs/safety.md, "Transition table"), modelled on PX4's
// commander: an explicit state, automatic transitions ranked by the conditions that cause
// them, and operator requests that are each accepted or refused with a reason.
//
//   BOOT --start--> DISARMED (or the latched state restored from the event log)
//   DISARMED --ARM [pre-arm checks pass]--> ARMED --condition--> TRIPPED (latched)
//   any --hardware/operator e-stop--> ESTOPPED (latched)
//   TRIPPED | ESTOPPED --RESET [every latched cause cleared]--> DISARMED
//   ARMED --DISARM--> DISARMED
//
// Pure: the conditions, the pre-arm verdict and the clearance of latched causes come in as
// values (computed by Monitor), so every transition is tested on its own.
#include <array>
#include <cstdint>

#include "talus/msg/OperatorRequest.hpp"
#include "talus/msg/SafetyStatus.hpp"

#include "talus/safety/trip_list.hpp"

namespace talus::safety {

struct MachineState {
  msg::SafetyState state = msg::SAFETY_STATE_BOOT;
  LatchedList latched;
  // Conditions that already held in DISARMED when an e-stop latched: not its causes, so not
  // latched; forgotten once they clear (should they come back, they are latched then).
  ConditionList preexisting;
  std::array<char, 65> armed_by{};  // operator identity of the last accepted ARM
  int64_t armed_time_ns = 0;
};

// What the event log says about the run before this one (event_log.hpp).
struct Restored {
  msg::SafetyState state = msg::SAFETY_STATE_DISARMED;  // DISARMED, TRIPPED or ESTOPPED
  LatchedList latched;
  // Winding I^2 t load per DeviceId recorded at a clean stop, already cooled over the downtime;
  // unknown (crash, no log) means MotorThermalParams::initial_fraction applies.
  bool thermal_known = false;
  std::array<double, 2> thermal_load{};
};

struct OperatorInput {
  msg::OperatorCommand command = msg::OPERATOR_ARM;
  uint64_t request_id = 0;
  int64_t publish_time_ns = 0;  // CLOCK_REALTIME of the requester
  const char* operator_id = "";
  const char* origin = "";
  const char* reason = "";
};

// Pre-arm verdict and reset clearance, computed by the caller for the same instant.
struct Permission {
  bool ok = true;
  const char* why_not = "";
};

// One change of state (or of the latched list), to be logged and published as a SafetyEvent.
struct Transition {
  bool happened = false;
  msg::SafetyState from = msg::SAFETY_STATE_BOOT;
  msg::SafetyState to = msg::SAFETY_STATE_BOOT;
  Trip cause;  // reason TRIP_NONE for operator transitions
  std::array<char, 65> operator_id{};
  std::array<char, 129> reason{};
  bool latched_only = false;  // state unchanged, a cause added to the latched list
};

struct Decision {
  bool accepted = false;
  msg::SafetyState resulting = msg::SAFETY_STATE_BOOT;
  std::array<char, 129> reason{};  // why refused, or what happened
  Transition transition;           // happened == false for refusals and no-ops
  // Permissive transitions (to ARMED, or out of a latched state) must reach the event log
  // (fsync) before commit(); restrictive ones are committed first and logged after.
  bool permissive = false;
};

class StateMachine {
 public:
  // BOOT -> DISARMED, or the latched state of the previous run.
  static Transition start(MachineState& m, const Restored& r, int64_t real_ns);

  // Automatic transitions for the conditions violated now (ranked, highest first):
  // e-stop reasons -> ESTOPPED from any state; any condition while ARMED -> TRIPPED;
  // while TRIPPED/ESTOPPED new causes are added to the latched list. Makes at most one
  // transition per call (the highest-ranked) and returns true if it did; call again until false.
  static bool on_conditions(MachineState& m, const ConditionList& active, Transition& out);

  // Decides an operator request without changing anything. `prearm` is used for ARM, `clear`
  // (every latched cause cleared, else the first that holds) for RESET. `now_real_ns` checks
  // the request's age against `max_request_age_ns` (ARM and RESET only).
  static Decision decide(const MachineState& m, const OperatorInput& in, const Permission& prearm,
                         const Permission& clear, int64_t now_real_ns, int64_t max_request_age_ns);

  // Applies an accepted decision's transition. `active` (the conditions of the decision's
  // instant) marks what already held when a DISARMED state is e-stopped.
  static void commit(MachineState& m, const Decision& d, int64_t real_ns, const ConditionList& active);
};

}  // namespace talus::safety
