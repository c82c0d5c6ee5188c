//! The shared scenes as [`Scene`] descriptions; the `World` builders of `samples` build these.

use glam::DVec2;

use super::human::{Ragdoll, RagdollOptions, RagdollSpec, human16};
use super::scene::{Scene, SceneBody, SceneHandles, SceneJoint, SceneShape};
use crate::{BodyType, Filter, MassData, Servo};

/// The scene indices of one ragdoll's bodies and joints.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RagdollParts {
    /// Body indices, in the order of [`RagdollSpec::links`].
    pub bodies: Vec<usize>,
    /// Joint indices, in the order of [`RagdollSpec::joints`].
    pub joints: Vec<usize>,
}

impl RagdollParts {
    /// The ids these indices were built as.
    #[must_use]
    pub fn resolve(&self, built: &SceneHandles) -> Ragdoll {
        Ragdoll {
            bodies: self.bodies.iter().map(|&i| built.bodies[i]).collect(),
            joints: self.joints.iter().map(|&i| built.joints[i]).collect(),
        }
    }
}

impl Scene {
    /// A static flat segment from `x = -half_width` to `+half_width` at `y = 0` (m).
    pub fn flat_ground(&mut self, half_width: f64, friction: f64) -> usize {
        self.add_body(SceneBody {
            friction,
            ..SceneBody::new(
                BodyType::Static,
                DVec2::ZERO,
                SceneShape::Segment {
                    a: DVec2::new(-half_width, 0.0),
                    b: DVec2::new(half_width, 0.0),
                },
            )
        })
    }

    /// A static box 2 m deep whose top face is at `y = 0`, centred on `center_x` (m).
    pub fn box_ground(&mut self, center_x: f64, half_width: f64, friction: f64) -> usize {
        self.add_body(SceneBody {
            friction,
            ..SceneBody::new(
                BodyType::Static,
                DVec2::new(center_x, -1.0),
                SceneShape::Box {
                    center: DVec2::ZERO,
                    half: DVec2::new(half_width, 1.0),
                },
            )
        })
    }

    /// A dynamic square box of half-size `half` (m) at `position` (m).
    pub fn dynamic_box(
        &mut self,
        position: DVec2,
        half: f64,
        density: f64,
        friction: f64,
    ) -> usize {
        self.add_body(SceneBody {
            friction,
            density,
            ..SceneBody::new(
                BodyType::Dynamic,
                position,
                SceneShape::Box {
                    center: DVec2::ZERO,
                    half: DVec2::splat(half),
                },
            )
        })
    }

    /// See [`super::pyramid`]: boxes of density 1, friction 0.6, bottom row first.
    pub fn pyramid(&mut self, origin: DVec2, base: usize, half: f64, spacing: f64) -> Vec<usize> {
        let mut out = Vec::with_capacity(base * (base + 1) / 2);
        let pitch = 2.0 * half + spacing;
        for row in 0..base {
            let n = base - row;
            let x0 = origin.x - 0.5 * (n as f64 - 1.0) * pitch;
            let y = origin.y + half + row as f64 * pitch;
            for i in 0..n {
                out.push(self.dynamic_box(DVec2::new(x0 + i as f64 * pitch, y), half, 1.0, 0.6));
            }
        }
        out
    }

    /// See [`super::vertical_stack`]: `count` unit boxes (density 1, friction 0.3), the bottom
    /// one resting on `y = origin.y`, shifted 1 cm left and right of `origin.x` in turn, bottom
    /// first. Returns their indices.
    pub fn vertical_stack(&mut self, origin: DVec2, count: usize) -> Vec<usize> {
        (0..count)
            .map(|i| {
                let offset = if i % 2 == 0 { -0.01 } else { 0.01 };
                let p = origin + DVec2::new(offset, 0.5 + i as f64);
                self.dynamic_box(p, 0.5, 1.0, 0.3)
            })
            .collect()
    }

    /// Box2D's Card House (its `sample_stacking.cpp`, from PEEL): cards 2 mm thick and 0.4 m
    /// tall (density 1, friction 0.7) leaning at 25 degrees in pairs, five pairs at the bottom,
    /// one fewer on each of the five storeys, flat cards across each storey's pairs, on the
    /// static box ground of [`Scene::box_ground`]. Returns the cards' indices.
    pub fn card_house(&mut self) -> Vec<usize> {
        self.box_ground(0.0, 40.0, 0.7);
        let (half_height, half_thickness) = (0.2, 0.001);
        let lean = 25f64.to_radians();
        let card = |scene: &mut Scene, position: DVec2, angle: f64| {
            scene.add_body(SceneBody {
                angle,
                friction: 0.7,
                ..SceneBody::new(
                    BodyType::Dynamic,
                    position,
                    SceneShape::Box {
                        center: DVec2::ZERO,
                        half: DVec2::new(half_thickness, half_height),
                    },
                )
            })
        };
        let mut cards = Vec::new();
        let (mut x0, mut y) = (0.0, half_height - 0.02);
        for pairs in (1..=5).rev() {
            let mut x = x0;
            for i in 0..pairs {
                if i != pairs - 1 {
                    let flat = DVec2::new(x + 0.25, y + half_height - 0.015);
                    cards.push(card(self, flat, 0.5 * std::f64::consts::PI));
                }
                cards.push(card(self, DVec2::new(x, y), -lean));
                x += 0.175;
                cards.push(card(self, DVec2::new(x, y), lean));
                x += 0.175;
            }
            y += 2.0 * half_height - 0.03;
            x0 += 0.175;
        }
        cards
    }

    /// Box2D's Arch (its `sample_stacking.cpp`): 17 stones (quadrilaterals, density 1, friction
    /// 0.6) about 4 m wide at the foot and 11 m tall with four 4 x 1 m boxes on the keystone,
    /// on a static segment at `y = 0`. Returns the stones' and the boxes' indices.
    pub fn arch(&mut self) -> Vec<usize> {
        // Box2D's corner points at a quarter scale: inner and outer edges of the left half.
        const INNER: [[f64; 2]; 9] = [
            [16.0, 0.0],
            [14.93803712795643, 5.133601056842984],
            [13.79871746027416, 10.24928069555078],
            [12.56252963284711, 15.34107019122473],
            [11.20040987372525, 20.39856541571217],
            [9.66521217819836, 25.40369899225096],
            [7.87179930638133, 30.3179337000085],
            [5.635199558196225, 35.03820717801641],
            [2.405937953536585, 39.09554102558315],
        ];
        const OUTER: [[f64; 2]; 9] = [
            [24.0, 0.0],
            [22.33619528222415, 6.02299846205841],
            [20.54936888969905, 12.00964361211476],
            [18.60854610798073, 17.9470321677465],
            [16.46769273811807, 23.81367936585418],
            [14.05325025774858, 29.57079353071012],
            [11.23551045834022, 35.13775818285372],
            [7.752568160730571, 40.30450679009583],
            [3.016931552701656, 44.28891593799322],
        ];
        let at = |p: [f64; 2]| 0.25 * DVec2::new(p[0], p[1]);
        let (inner, outer) = (INNER.map(at), OUTER.map(at));
        let mirror = |p: DVec2| DVec2::new(-p.x, p.y);
        self.flat_ground(100.0, 0.6);
        let stone = |scene: &mut Scene, corners: [DVec2; 4]| {
            scene.add_body(SceneBody {
                friction: 0.6,
                ..SceneBody::new(BodyType::Dynamic, DVec2::ZERO, SceneShape::Quad { corners })
            })
        };
        let mut out = Vec::new();
        for i in 0..8 {
            out.push(stone(
                self,
                [inner[i], outer[i], outer[i + 1], inner[i + 1]],
            ));
        }
        for i in 0..8 {
            let corners = [outer[i], inner[i], inner[i + 1], outer[i + 1]].map(mirror);
            out.push(stone(self, corners));
        }
        let key = [inner[8], outer[8], mirror(outer[8]), mirror(inner[8])];
        out.push(stone(self, key));
        for i in 0..4 {
            let position = DVec2::new(0.0, 0.5 + outer[8].y + i as f64);
            out.push(self.add_body(SceneBody {
                friction: 0.6,
                ..SceneBody::new(
                    BodyType::Dynamic,
                    position,
                    SceneShape::Box {
                        center: DVec2::ZERO,
                        half: DVec2::new(2.0, 0.5),
                    },
                )
            }));
        }
        out
    }

    /// A box `ratio` times as heavy as the 1 kg box it rests on (both unit boxes, friction
    /// 0.6), on the static box ground of [`Scene::box_ground`]. Returns (light, heavy).
    pub fn heavy_on_light(&mut self, ratio: f64) -> (usize, usize) {
        self.box_ground(0.0, 20.0, 0.6);
        let light = self.dynamic_box(DVec2::new(0.0, 0.5), 0.5, 1.0, 0.6);
        let heavy = self.dynamic_box(DVec2::new(0.0, 1.5), 0.5, ratio, 0.6);
        (light, heavy)
    }

    /// Box2D's High Mass Ratio 2 (its `sample_robustness.cpp`): a 20 m box (400 kg) dropped
    /// from 15 m onto two unit boxes (1 kg) 18 m apart, density 1 and friction 0.6 throughout,
    /// on the static box ground of [`Scene::box_ground`]. Returns ([small, small], big).
    pub fn high_mass_ratio_2(&mut self) -> ([usize; 2], usize) {
        self.box_ground(0.0, 50.0, 0.6);
        let left = self.dynamic_box(DVec2::new(-9.0, 0.5), 0.5, 1.0, 0.6);
        let right = self.dynamic_box(DVec2::new(9.0, 0.5), 0.5, 1.0, 0.6);
        let big = self.dynamic_box(DVec2::new(0.0, 26.0), 10.0, 1.0, 0.6);
        ([left, right], big)
    }

    /// Box2D's High Mass Ratio 1: three pyramids of base 10 (2 m boxes, density 1, friction
    /// 0.6) 22 m apart, each with its top box 100, 200 and 300 times as dense and 2 m above its
    /// place, on the static box ground of [`Scene::box_ground`]. Returns the heavy boxes.
    pub fn high_mass_ratio_1(&mut self) -> [usize; 3] {
        self.box_ground(0.0, 50.0, 0.6);
        std::array::from_fn(|j| {
            let offset = -20.0 + 22.0 * j as f64;
            let mut heavy = 0;
            for row in 0..10 {
                let n = 10 - row;
                for i in 0..n {
                    let x = offset + 2.0 * (i as f64 - 0.5 * n as f64);
                    let y = 1.0 + 2.0 * row as f64;
                    if n == 1 {
                        let density = 100.0 * (j as f64 + 1.0);
                        heavy = self.dynamic_box(DVec2::new(x, y + 2.0), 1.0, density, 0.6);
                    } else {
                        self.dynamic_box(DVec2::new(x, y), 1.0, 1.0, 0.6);
                    }
                }
            }
            heavy
        })
    }

    /// See [`super::ball_and_chain`]. Returns (link indices, joint indices, ball index).
    pub fn ball_and_chain(
        &mut self,
        anchor: DVec2,
        count: usize,
    ) -> (Vec<usize>, Vec<usize>, usize) {
        let pin = self.add_body(SceneBody::new(
            BodyType::Static,
            anchor,
            SceneShape::Circle {
                center: DVec2::ZERO,
                radius: 0.05,
            },
        ));
        // The pin's shape collides with nothing.
        self.bodies[pin].filter = Filter {
            category_bits: 0,
            mask_bits: 0,
            group: 0,
        };
        let filter = Filter {
            group: -7,
            ..Filter::default()
        };
        let mut links = Vec::with_capacity(count);
        let mut joints = Vec::with_capacity(count + 1);
        let mut prev = pin;
        for i in 0..count {
            let b = self.add_body(SceneBody {
                density: 20.0,
                filter,
                ..SceneBody::new(
                    BodyType::Dynamic,
                    anchor + DVec2::new(0.5 + i as f64, 0.0),
                    SceneShape::Capsule {
                        a: DVec2::new(-0.5, 0.0),
                        b: DVec2::new(0.5, 0.0),
                        radius: 0.125,
                    },
                )
            });
            joints.push(self.add_joint(prev, b, anchor + DVec2::new(i as f64, 0.0)));
            links.push(b);
            prev = b;
        }
        let ball_radius = 4.0;
        let ball = self.add_body(SceneBody {
            density: 80.0,
            filter,
            ..SceneBody::new(
                BodyType::Dynamic,
                anchor + DVec2::new(count as f64 + ball_radius, 0.0),
                SceneShape::Circle {
                    center: DVec2::ZERO,
                    radius: ball_radius,
                },
            )
        });
        joints.push(self.add_joint(prev, ball, anchor + DVec2::new(count as f64, 0.0)));
        (links, joints, ball)
    }

    /// See [`super::joint_grid`]. Returns the body indices, row-major from the top.
    pub fn joint_grid(&mut self, origin: DVec2, n: usize) -> Vec<usize> {
        let filter = Filter {
            category_bits: 2,
            mask_bits: !2,
            group: 0,
        };
        let mut bodies = Vec::with_capacity(n * n);
        for row in 0..n {
            for col in 0..n {
                let body_type = if row == 0 {
                    BodyType::Static
                } else {
                    BodyType::Dynamic
                };
                bodies.push(self.add_body(SceneBody {
                    filter,
                    ..SceneBody::new(
                        body_type,
                        origin + DVec2::new(col as f64, -(row as f64)),
                        SceneShape::Circle {
                            center: DVec2::ZERO,
                            radius: 0.4,
                        },
                    )
                }));
            }
        }
        for row in 0..n {
            for col in 0..n {
                let here = bodies[row * n + col];
                let p = origin + DVec2::new(col as f64, -(row as f64));
                if col + 1 < n && row > 0 {
                    self.add_joint(here, bodies[row * n + col + 1], p + DVec2::new(0.5, 0.0));
                }
                if row + 1 < n {
                    self.add_joint(here, bodies[(row + 1) * n + col], p + DVec2::new(0.0, -0.5));
                }
            }
        }
        bodies
    }

    /// One ragdoll of `spec`, placed as `options` say; its links get density-free explicit mass
    /// data from the spec.
    pub fn ragdoll(&mut self, spec: &RagdollSpec, options: &RagdollOptions) -> RagdollParts {
        let filter = Filter {
            group: options.group,
            ..Filter::default()
        };
        let bodies: Vec<usize> = spec
            .links
            .iter()
            .map(|link| {
                let c = link.center;
                let shape = link.shape.moved(-c);
                self.add_body(SceneBody {
                    velocity: options.velocity,
                    friction: options.friction,
                    mass: Some(MassData {
                        mass: link.mass,
                        center: DVec2::ZERO,
                        inertia: link.inertia,
                    }),
                    filter,
                    ..SceneBody::new(BodyType::Dynamic, options.position + c, shape)
                })
            })
            .collect();
        let joints = spec
            .joints
            .iter()
            .map(|j| {
                self.joints.push(SceneJoint {
                    body_a: bodies[j.parent],
                    body_b: bodies[j.child],
                    anchor: options.position + j.anchor,
                    limits: options.limits.then_some(j.limits),
                    servo: options.servos.then_some(Servo {
                        target_angle: 0.0,
                        target_rate: 0.0,
                        stiffness: j.stiffness,
                        damping: j.damping,
                        max_torque: j.max_torque,
                    }),
                });
                self.joints.len() - 1
            })
            .collect();
        RagdollParts { bodies, joints }
    }

    /// See [`super::ragdoll_row`]: flat ground and `count` servo-held human ragdolls standing
    /// `spacing` (m) apart, each in its own filter group.
    pub fn ragdoll_row(&mut self, count: usize, spacing: f64) -> Vec<RagdollParts> {
        let spec = human16();
        let half = 0.5 * spacing * count as f64 + 5.0;
        self.flat_ground(half, 0.8);
        (0..count)
            .map(|i| {
                let x = (i as f64 - 0.5 * (count as f64 - 1.0)) * spacing;
                self.ragdoll(
                    &spec,
                    &RagdollOptions {
                        position: DVec2::new(x, 0.0),
                        group: -(i as i32) - 1,
                        ..RagdollOptions::default()
                    },
                )
            })
            .collect()
    }

    /// A ragdoll pile: a static box 6 m wide with 8 m walls, and `count` limp human ragdolls
    /// (joint limits on, no servos) in columns 1.2 m apart, rows 2 m apart, dropped from rest.
    pub fn ragdoll_pile(&mut self, count: usize) -> Vec<RagdollParts> {
        let spec = human16();
        self.box_ground(0.0, 3.5, 0.6);
        for x in [-3.25, 3.25] {
            self.add_body(SceneBody::new(
                BodyType::Static,
                DVec2::new(x, 4.0),
                SceneShape::Box {
                    center: DVec2::ZERO,
                    half: DVec2::new(0.25, 4.0),
                },
            ));
        }
        (0..count)
            .map(|i| {
                let column = i % 4;
                let row = i / 4;
                // Alternate rows lean a little so the pile does not stack into columns.
                let x = -1.8 + 1.2 * column as f64 + if row % 2 == 0 { 0.0 } else { 0.3 };
                self.ragdoll(
                    &spec,
                    &RagdollOptions {
                        position: DVec2::new(x, 0.2 + 2.0 * row as f64),
                        group: -(i as i32) - 1,
                        servos: false,
                        friction: 0.6,
                        ..RagdollOptions::default()
                    },
                )
            })
            .collect()
    }
}
