//! The inertias of [`crate::inertia`] in two lanes ([`crate::lanes`]), with the operations the
//! paired joint kernels apply: every joint of a pair rotates about the same coordinate axis `A`.

use crate::inertia::{ArticulatedInertia, CentroidalInertia, OriginInertia};
use crate::joint::CoordinateAxis;
use crate::lanes::{F2, Frc2, Mot2, V3};
use crate::symmetric::Sym3;

/// Position of entry `(i, j)` in the six entries `xx, yy, zz, xy, xz, yz`.
#[inline(always)]
const fn at(i: usize, j: usize) -> usize {
    if i == j { i } else { i + j + 2 }
}

/// The axis `A` and the two others `(p, q)` in rotation order.
#[inline(always)]
const fn axes<A: CoordinateAxis>() -> (usize, usize, usize) {
    (A::INDEX, (A::INDEX + 1) % 3, (A::INDEX + 2) % 3)
}

/// Two symmetric 3×3 matrices.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Sym2(pub(crate) [F2; 6]);

impl Sym2 {
    fn from_lanes(a: &Sym3, b: &Sym3) -> Self {
        let mut e = [F2::default(); 6];
        for i in 0..3 {
            for j in i..3 {
                e[at(i, j)] = F2([a.get(i, j), b.get(i, j)]);
            }
        }
        Sym2(e)
    }

    #[inline(always)]
    fn lane(&self, l: usize) -> Sym3 {
        let e = &self.0;
        Sym3::new([
            e[0].lane(l),
            e[1].lane(l),
            e[2].lane(l),
            e[3].lane(l),
            e[4].lane(l),
            e[5].lane(l),
        ])
    }

    #[inline(always)]
    pub(crate) fn get(&self, i: usize, j: usize) -> F2 {
        self.0[at(i, j)]
    }

    #[inline(always)]
    fn mul(&self, v: &V3) -> V3 {
        let [xx, yy, zz, xy, xz, yz] = self.0;
        let [x, y, z] = v.0;
        V3([
            xx * x + xy * y + xz * z,
            xy * x + yy * y + yz * z,
            xz * x + yz * y + zz * z,
        ])
    }

    #[inline(always)]
    fn column<A: CoordinateAxis>(&self) -> V3 {
        let a = A::INDEX;
        V3([self.get(a, 0), self.get(a, 1), self.get(a, 2)])
    }

    /// `S (x e_p + y e_q)`.
    #[inline(always)]
    fn column_p_q<A: CoordinateAxis>(&self, x: F2, y: F2) -> V3 {
        let (_, p, q) = axes::<A>();
        V3([
            self.get(0, p) * x + self.get(0, q) * y,
            self.get(1, p) * x + self.get(1, q) * y,
            self.get(2, p) * x + self.get(2, q) * y,
        ])
    }

    /// `S − s u uᵀ`.
    #[inline(always)]
    fn minus_outer(&self, u: &V3, s: F2) -> Self {
        let w = *u * s;
        let [xx, yy, zz, xy, xz, yz] = self.0;
        let ([ux, uy, uz], [wx, wy, wz]) = (u.0, w.0);
        Sym2([
            xx - wx * ux,
            yy - wy * uy,
            zz - wz * uz,
            xy - wx * uy,
            xz - wx * uz,
            yz - wy * uz,
        ])
    }

    /// `S − (u wᵀ + w uᵀ) + d 1`.
    #[inline(always)]
    fn minus_symmetric_outer_plus_diagonal(&self, u: &V3, w: &V3, d: F2) -> Self {
        let [xx, yy, zz, xy, xz, yz] = self.0;
        let ([ux, uy, uz], [wx, wy, wz]) = (u.0, w.0);
        Sym2([
            xx - (ux * wx + ux * wx) + d,
            yy - (uy * wy + uy * wy) + d,
            zz - (uz * wz + uz * wz) + d,
            xy - (ux * wy + wx * uy),
            xz - (ux * wz + wx * uz),
            yz - (uy * wz + wy * uz),
        ])
    }

    /// `E S Eᵀ` for `E = Rot(A, θ)`.
    #[inline(always)]
    fn conjugate<A: CoordinateAxis>(&self, s: F2, c: F2) -> Self {
        let (a, p, q) = axes::<A>();
        let mut out = *self;
        let (ap, aq) = (self.get(a, p), self.get(a, q));
        out.0[at(a, p)] = c * ap - s * aq;
        out.0[at(a, q)] = s * ap + c * aq;
        out.plane_turned::<A>(self, s, c);
        out
    }

    /// Writes the `(p, q)` block of `from` turned by `Rot(A, θ)` into `self`.
    #[inline(always)]
    fn plane_turned<A: CoordinateAxis>(&mut self, from: &Sym2, s: F2, c: F2) {
        let (_, p, q) = axes::<A>();
        let (pp, qq, pq) = (from.get(p, p), from.get(q, q), from.get(p, q));
        let (cc, ss, cs) = (c * c, s * s, c * s);
        let cross = (cs + cs) * pq;
        self.0[at(p, p)] = cc * pp - cross + ss * qq;
        self.0[at(q, q)] = ss * pp + cross + cc * qq;
        self.0[at(p, q)] = cs * (pp - qq) + (cc - ss) * pq;
    }
}

impl std::ops::AddAssign for Sym2 {
    #[inline(always)]
    fn add_assign(&mut self, o: Sym2) {
        for (x, y) in self.0.iter_mut().zip(o.0) {
            *x += y;
        }
    }
}

/// Two [`CentroidalInertia`]s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Centroidal2 {
    mass: F2,
    com: V3,
    rotational: Sym2,
}

impl Centroidal2 {
    pub(crate) fn from_lanes(a: &CentroidalInertia, b: &CentroidalInertia) -> Self {
        Self {
            mass: F2([a.mass, b.mass]),
            com: V3::from_lanes(&a.com, &b.com),
            rotational: Sym2::from_lanes(&a.rotational, &b.rotational),
        }
    }

    /// The velocity-product force `v ×* (I v)` (Newton–Euler at zero acceleration) in both lanes:
    /// `f_lin = m ω × v_c`, `f_ang = ω × (I_c ω) + c × f_lin`.
    #[inline(always)]
    pub(crate) fn bias(&self, v: &Mot2) -> Frc2 {
        let (w, c) = (&v.angular, &self.com);
        let vc = v.linear - c.cross(w);
        let linear = w.cross(&vc) * self.mass;
        let angular = w.cross(&self.rotational.mul(w)) + c.cross(&linear);
        Frc2 { linear, angular }
    }

    /// [`CentroidalInertia::newton_euler`] in both lanes.
    #[inline(always)]
    pub(crate) fn newton_euler(&self, v: &Mot2, a: &Mot2) -> Frc2 {
        let (w, alpha, c) = (&v.angular, &a.angular, &self.com);
        let vc = v.linear - c.cross(w);
        let ac = a.linear - c.cross(alpha);
        let linear = (ac + w.cross(&vc)) * self.mass;
        let angular =
            self.rotational.mul(alpha) + w.cross(&self.rotational.mul(w)) + c.cross(&linear);
        Frc2 { linear, angular }
    }
}

/// Two [`OriginInertia`]s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Origin2 {
    mass: F2,
    h: V3,
    rotational: Sym2,
}

impl Origin2 {
    pub(crate) fn from_lanes(a: &OriginInertia, b: &OriginInertia) -> Self {
        Self {
            mass: F2([a.mass, b.mass]),
            h: V3::from_lanes(&a.h, &b.h),
            rotational: Sym2::from_lanes(&a.rotational, &b.rotational),
        }
    }

    /// Lane `l`.
    #[inline(always)]
    pub(crate) fn lane(&self, l: usize) -> OriginInertia {
        OriginInertia {
            mass: self.mass.lane(l),
            h: self.h.lane(l),
            rotational: self.rotational.lane(l),
        }
    }

    /// Both lanes added.
    #[inline(always)]
    pub(crate) fn lane_sum(&self) -> OriginInertia {
        let mut y = self.lane(0);
        y += self.lane(1);
        y
    }

    /// [`OriginInertia::in_parent`] for `λMi = (Rot(A, θ), t)`.
    #[inline(always)]
    pub(crate) fn in_parent<A: CoordinateAxis>(&self, s: F2, c: F2, t: &V3) -> Self {
        let m = self.mass;
        let y = self.h.rotate::<A>(s, c);
        let w = y + *t * (m * 0.5);
        let ty = t.dot(&y);
        let diagonal = ty + ty + m * t.dot(t);
        Self {
            mass: m,
            h: y + *t * m,
            rotational: self
                .rotational
                .conjugate::<A>(s, c)
                .minus_symmetric_outer_plus_diagonal(t, &w, diagonal),
        }
    }

    /// `I [0; e_A]`: `(e_A × h, I_O e_A)`.
    #[inline(always)]
    pub(crate) fn angular_column<A: CoordinateAxis>(&self) -> Frc2 {
        Frc2 {
            linear: self.h.cross_axis::<A>(-F2::splat(1.0)),
            angular: self.rotational.column::<A>(),
        }
    }
}

impl std::ops::AddAssign for Origin2 {
    #[inline(always)]
    fn add_assign(&mut self, o: Origin2) {
        self.mass += o.mass;
        self.h += o.h;
        self.rotational += o.rotational;
    }
}

/// Two [`ArticulatedInertia`]s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Artic2 {
    a: Sym2,
    b: [V3; 3],
    c: Sym2,
}

impl From<&Origin2> for Artic2 {
    #[inline(always)]
    fn from(i: &Origin2) -> Self {
        let [hx, hy, hz] = i.h.0;
        let zero = F2::default();
        let mut a = Sym2::default();
        a.0[0] = i.mass;
        a.0[1] = i.mass;
        a.0[2] = i.mass;
        Self {
            a,
            // −[h]× by columns: −h × e_j.
            b: [
                V3([zero, -hz, hy]),
                V3([hz, zero, -hx]),
                V3([-hy, hx, zero]),
            ],
            c: i.rotational,
        }
    }
}

impl Artic2 {
    /// Both lanes added.
    #[inline(always)]
    pub(crate) fn lane_sum(&self) -> ArticulatedInertia {
        let sym = |s: &Sym2| {
            let mut x = s.lane(0);
            x += s.lane(1);
            x
        };
        ArticulatedInertia {
            a: sym(&self.a),
            b: [
                self.b[0].lane_sum(),
                self.b[1].lane_sum(),
                self.b[2].lane_sum(),
            ],
            c: sym(&self.c),
        }
    }

    /// `U = I [0; e_A]`.
    #[inline(always)]
    pub(crate) fn angular_column<A: CoordinateAxis>(&self) -> Frc2 {
        Frc2 {
            linear: self.b[A::INDEX],
            angular: self.c.column::<A>(),
        }
    }

    /// [`ArticulatedInertia::project_out_axis`] in both lanes.
    #[inline(always)]
    pub(crate) fn project_out_axis<A: CoordinateAxis>(&self, dinv: F2) -> Self {
        let (a, p, q) = axes::<A>();
        let ul = self.b[a];
        let (uwp, uwq) = (self.c.get(a, p), self.c.get(a, q));
        let (sp, sq) = (uwp * dinv, uwq * dinv);
        let mut b = [V3::default(); 3];
        b[p] = self.b[p] - ul * sp;
        b[q] = self.b[q] - ul * sq;
        let mut c = Sym2::default();
        c.0[at(p, p)] = self.c.get(p, p) - uwp * sp;
        c.0[at(q, q)] = self.c.get(q, q) - uwq * sq;
        c.0[at(p, q)] = self.c.get(p, q) - uwp * sq;
        Self {
            a: self.a.minus_outer(&ul, dinv),
            b,
            c,
        }
    }

    /// [`ArticulatedInertia::apply_projected`] in both lanes.
    #[inline(always)]
    pub(crate) fn apply_projected<A: CoordinateAxis>(&self, m: &Mot2) -> Frc2 {
        let (_, p, q) = axes::<A>();
        let (v, w) = (&m.linear, &m.angular);
        let (b, c) = (&self.b, &self.c);
        let (wp, wq) = (w.at(p), w.at(q));
        let mut angular = V3::default();
        angular.0[p] = b[p].dot(v) + c.get(p, p) * wp + c.get(p, q) * wq;
        angular.0[q] = b[q].dot(v) + c.get(p, q) * wp + c.get(q, q) * wq;
        Frc2 {
            linear: self.a.column_p_q::<A>(v.at(p), v.at(q)) + b[p] * wp + b[q] * wq,
            angular,
        }
    }

    /// [`ArticulatedInertia::projected_in_parent`] in both lanes.
    #[inline(always)]
    pub(crate) fn projected_in_parent<A: CoordinateAxis>(&self, s: F2, c: F2, t: &V3) -> Self {
        let (_, p, q) = axes::<A>();
        let am = self.a.conjugate::<A>(s, c);
        let (ep, eq) = (self.b[p].rotate::<A>(s, c), self.b[q].rotate::<A>(s, c));
        let mut b = [V3::default(); 3];
        b[p] = ep * c - eq * s;
        b[q] = ep * s + eq * c;
        let mut cm = Sym2::default();
        cm.plane_turned::<A>(&self.c, s, c);
        let [tx, ty, tz] = t.0;
        // Columns of A [t]×: A (t × e_j), e.g. A (0, t_z, −t_y) for j = 0.
        let col = |j: usize| V3([am.get(0, j), am.get(1, j), am.get(2, j)]);
        let (a0, a1, a2) = (col(0), col(1), col(2));
        let ar = [a1 * tz - a2 * ty, a2 * tx - a0 * tz, a0 * ty - a1 * tx];
        let mut w = [V3::default(); 3];
        w[p] = t.cross(&b[p]);
        w[q] = t.cross(&b[q]);
        let rar = [t.cross(&ar[0]), t.cross(&ar[1]), t.cross(&ar[2])];
        let two = |x: F2| x + x;
        let c = Sym2([
            cm.get(0, 0) + two(w[0].at(0)) - rar[0].at(0),
            cm.get(1, 1) + two(w[1].at(1)) - rar[1].at(1),
            cm.get(2, 2) + two(w[2].at(2)) - rar[2].at(2),
            cm.get(0, 1) + w[1].at(0) + w[0].at(1) - rar[1].at(0),
            cm.get(0, 2) + w[2].at(0) + w[0].at(2) - rar[2].at(0),
            cm.get(1, 2) + w[2].at(1) + w[1].at(2) - rar[2].at(1),
        ]);
        Self {
            a: am,
            b: [b[0] - ar[0], b[1] - ar[1], b[2] - ar[2]],
            c,
        }
    }
}

impl std::ops::AddAssign for Artic2 {
    #[inline(always)]
    fn add_assign(&mut self, o: Artic2) {
        self.a += o.a;
        for (x, y) in self.b.iter_mut().zip(o.b) {
            *x += y;
        }
        self.c += o.c;
    }
}
