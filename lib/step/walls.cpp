#include "step/walls.hpp"

#include <algorithm>

namespace breccia {

double wall_length(const World& w, std::size_t k) {
  const Wall& q = w.walls[k];
  if (q.span_a < 0 || q.span_b < 0) return q.length;
  // Parallel walls facing each other: n_b = -n_a, so the gap is -(off_a + off_b).
  const double gap = -(w.walls[q.span_a].offset + w.walls[q.span_b].offset);
  return gap > 0.0 ? gap : 0.0;
}

void update_walls(World& w) {
  const double dt = w.config.dt;
  std::vector<std::int32_t> touching(w.walls.size(), 0);
  for (std::size_t k = 0; k < w.wall_contacts.size(); ++k) ++touching[w.wall_contacts.wall[k]];
  for (std::size_t k = 0; k < w.walls.size(); ++k) {
    Wall& q = w.walls[k];
    const double len = wall_length(w, k);
    q.contacts = touching[k];
    const double previous = q.stress;
    q.stress = len > 0.0 ? q.force_n / len : 0.0;
    if (q.mode == WallMode::stress) {
      // Close servo_alpha of the error in one step: a wall displacement dx
      // changes the stress by kn * contacts * dx / length.
      const double kn = w.materials[q.material].kn;
      const double c = std::max<std::int32_t>(q.contacts, 1);
      const double gain = q.servo_alpha * len / (kn * c * dt);
      const double e = q.target_stress - q.stress;
      if (q.servo_integral > 0.0) {
        // Incremental PI: the velocity carries the integral; clamping it is
        // the anti-windup.
        const double de = e - (q.target_stress - previous);
        q.velocity = std::clamp(q.velocity + gain * (de + q.servo_integral * dt * e), -q.max_speed, q.max_speed);
      } else {
        q.velocity = std::clamp(gain * e, -q.max_speed, q.max_speed);
      }
    }
  }
  for (Wall& q : w.walls) q.offset += q.velocity * dt;
}

}  // namespace breccia
