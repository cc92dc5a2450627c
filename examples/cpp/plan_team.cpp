// Plans a small team with libsslplan through the C++ wrapper and prints each robot's
// trajectory. Build: see CMakeLists.txt beside this file.
#include <sslplan.hpp>

#include <iostream>
#include <vector>

int main() {
    try {
        // What blue sees: three of its robots, two yellow robots in the way, the ball.
        sslplan::World world;
        world.robots = {
            {SSLPLAN_TEAM_BLUE, 0, {-4.0, 0.0}, {0.0, 0.0}, 0.0, 0.0},
            {SSLPLAN_TEAM_BLUE, 1, {-3.0, 2.0}, {1.0, 0.0}, 0.0, 0.0},
            {SSLPLAN_TEAM_BLUE, 2, {-3.0, -2.0}, {0.0, 0.5}, 0.0, 0.0},
            {SSLPLAN_TEAM_YELLOW, 0, {-1.5, 0.2}, {0.0, 0.0}, 3.1, 0.0},
            {SSLPLAN_TEAM_YELLOW, 1, {-1.0, -1.0}, {-0.5, 0.0}, 3.1, 0.0},
        };
        world.has_ball = true;
        world.ball = {{0.0, 0.0}, {0.0, 0.0}};

        std::vector<sslplan::MoveRequest> requests = {
            sslplan::move_to(0, {1.0, 0.0}),
            sslplan::move_to(1, {0.5, -2.0}),
            sslplan::move_to(2, {1.5, 1.0}),
            sslplan::move_to(5, {0.0, 3.0}), // not on the field: no plan, stop it
        };
        requests[1].options = SSLPLAN_MOVE_ORIENTATION;
        requests[1].orientation = 1.57;

        sslplan::TeamPlanner blue(SSLPLAN_TEAM_BLUE);
        for (const sslplan::Plan &plan : blue.plan(world, requests)) {
            std::cout << "robot " << plan << "\n";
            if (plan.status != SSLPLAN_OK) {
                continue;
            }
            const sslplan::Composed2d traj = sslplan::trajectory(plan);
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
