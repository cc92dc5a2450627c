// Plans a small team with libsslplan through the C++ wrapper and prints each robot's
// trajectory. Build: see CMakeLists.txt beside this file.
#include <sslplan.hpp>

#include <iostream>
#include <vector>

int main() {
    struct Robot {
        unsigned id;
        sslplan::Vec2 pos, vel, dest;
    };
    const std::vector<Robot> team = {
        {0, {-4.0, 0.0}, {0.0, 0.0}, {-1.0, 1.0}},
        {1, {-3.0, 2.0}, {1.0, 0.0}, {0.0, -2.0}},
        {2, {-3.0, -2.0}, {0.0, 0.5}, {1.5, 0.5}},
    };
    const sslplan::Limits limits{3.0, 3.0};
    try {
        for (const Robot &r : team) {
            const sslplan::Traj2d traj(r.pos, r.vel, r.dest, limits);
            std::cout << "robot " << r.id << ": " << traj << "\n";
            for (double t = 0.0; t < traj.total_time(); t += 0.5) {
                std::cout << "  t " << t << " s: " << traj.state(t) << "\n";
            }
        }
    } catch (const sslplan::Error &e) {
        std::cerr << e << "\n";
        return 1;
    }
    return 0;
}
