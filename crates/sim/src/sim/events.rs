//! Contacts, bot crashes, field exits and defense area entries of a tick, on the one
//! contact model ([`crate::contact`]).

use super::{Sim, TickEvent};
use sslplan_world::ROBOT_RADIUS;

impl Sim {
    pub(super) fn detect_events(&mut self, dt: f64) {
        let n = self.bodies.len();
        self.tick_events.clear();
        for i in 0..n {
            for j in (i + 1)..n {
                let (a, b) = (&self.bodies[i], &self.bodies[j]);
                if !(a.planned || b.planned) {
                    continue;
                }
                let gap = crate::contact::gap(a.pos, b.pos);
                for k in [i, j] {
                    self.min_gap[k] = self.min_gap[k].min(gap);
                }
                let start = self.contact.update((i, a.pos, a.vel), (j, b.pos, b.vel));
                if let Some(c) = start {
                    self.events.contacts += 1;
                    if c.crash {
                        self.events.bot_crashes += 1;
                    }
                    self.tick_events.push(TickEvent {
                        bodies: (i, j),
                        pos: 0.5 * (a.pos + b.pos),
                        crash: c.crash,
                    });
                }
                let overlap = gap < 0.0;
                if overlap {
                    for k in [i, j] {
                        if self.bodies[k].planned {
                            self.inside_s[k] += dt;
                        }
                    }
                }
            }
        }
        let play = self.scenario.field.playing_area();
        for (i, b) in self.bodies.iter().enumerate() {
            if !b.planned {
                continue;
            }
            let out = !play.contains(b.pos);
            if out && !self.outside[i] {
                self.events.field_exits += 1;
            }
            self.outside[i] = out;
        }
        if self.scenario.defense_areas {
            let das = [
                self.scenario.field.own_defense_area(),
                self.scenario.field.opponent_defense_area(),
            ];
            for (i, b) in self.bodies.iter().enumerate() {
                if !b.planned {
                    continue;
                }
                let inside = das
                    .iter()
                    .any(|da| da.signed_distance(b.pos) < ROBOT_RADIUS);
                if inside && !self.in_defense[i] {
                    self.events.defense_area_entries += 1;
                }
                self.in_defense[i] = inside;
            }
        }
    }
}
