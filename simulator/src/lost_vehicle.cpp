#include "continuum/sim/lost_vehicle.hpp"

namespace continuum::sim {

LostVehicleAction lose_vehicle(World& world, int id, VehicleInterface interface) {
  if (flies_setpoints(interface)) return LostVehicleAction::kAutopilotLands;
  world.stop_motors(id);
  return LostVehicleAction::kMotorsStopped;
}

}  // namespace continuum::sim
