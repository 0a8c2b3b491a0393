//! A bounding volume hierarchy built with the binned surface area heuristic
//! (SAH, 12 bins per axis), flattened depth-first so the left child of node
//! `i` is node `i + 1`.
//!
//! The BVH stores primitive indices only; the caller owns the primitives and
//! supplies the intersection test, so one BVH serves any primitive type.

use crate::geom::{Aabb, Ray};
use glam::DVec3;

const BINS: usize = 12;
const LEAF_SIZE: usize = 4;
/// Cost of one traversal step relative to one primitive test.
const TRAVERSAL_COST: f64 = 0.5;

#[derive(Clone, Copy, Debug)]
struct Node {
    bounds: Aabb,
    /// Leaf: first index into `order`. Interior: index of the right child.
    offset: u32,
    /// Leaf: number of primitives (> 0). Interior: 0.
    count: u16,
    /// Interior: the split axis (0, 1, 2), for front-to-back traversal.
    axis: u8,
}

/// A flattened BVH over primitives given by their bounds.
#[derive(Clone, Debug)]
pub struct Bvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
}

impl Bvh {
    /// Builds the hierarchy over `bounds[i]`, one box per primitive.
    /// Deterministic: the same input gives the same tree.
    #[must_use]
    pub fn build(bounds: &[Aabb]) -> Bvh {
        let mut order: Vec<u32> = (0..bounds.len() as u32).collect();
        let centers: Vec<DVec3> = bounds.iter().map(Aabb::center).collect();
        let mut nodes = Vec::with_capacity(bounds.len().max(1) * 2 / LEAF_SIZE + 1);
        if !bounds.is_empty() {
            build_rec(bounds, &centers, &mut order, 0, &mut nodes);
        }
        Bvh { nodes, order }
    }

    /// The primitive indices in leaf order (callers may reorder their
    /// primitives by this for locality and then use [`Bvh::leaf_order`]).
    #[must_use]
    pub fn leaf_order(&self) -> &[u32] {
        &self.order
    }

    /// Bounds of everything (empty box for no primitives).
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        self.nodes.first().map_or(Aabb::EMPTY, |n| n.bounds)
    }

    /// Number of nodes.
    #[must_use]
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Visits the primitives whose leaves the ray reaches, front to back,
    /// calling `hit(slot, index, t_max)` where `slot` is the position in
    /// [`Bvh::leaf_order`] and `index` the primitive index; `hit` returns the
    /// hit distance if the primitive is hit closer than `t_max`. Returns the
    /// nearest hit's `(t, slot)`.
    pub fn traverse(
        &self,
        ray: &Ray,
        mut t_max: f64,
        mut hit: impl FnMut(usize, u32, f64) -> Option<f64>,
    ) -> Option<(f64, usize)> {
        if self.nodes.is_empty() {
            return None;
        }
        let inv = ray.dir.recip();
        let neg = [inv.x < 0.0, inv.y < 0.0, inv.z < 0.0];
        let mut best = None;
        let mut stack = [0u32; 64];
        let mut sp = 0usize;
        let mut i = 0usize;
        loop {
            let n = &self.nodes[i];
            if n.bounds.hit(ray.origin, inv, t_max).is_some() {
                if n.count > 0 {
                    let start = n.offset as usize;
                    for slot in start..start + n.count as usize {
                        if let Some(t) = hit(slot, self.order[slot], t_max) {
                            t_max = t;
                            best = Some((t, slot));
                        }
                    }
                } else {
                    // Visit the child on the ray's near side first.
                    let (near, far) = if neg[n.axis as usize] {
                        (n.offset as usize, i + 1)
                    } else {
                        (i + 1, n.offset as usize)
                    };
                    if sp < stack.len() {
                        stack[sp] = far as u32;
                        sp += 1;
                        i = near;
                        continue;
                    }
                    // Stack exhausted (depth > 64 cannot happen with SAH on
                    // finite input, but never skip geometry silently).
                    if let Some(r) = self.traverse_from(ray, t_max, far, &mut hit) {
                        t_max = r.0;
                        best = Some(r);
                    }
                    i = near;
                    continue;
                }
            }
            if sp == 0 {
                break;
            }
            sp -= 1;
            i = stack[sp] as usize;
        }
        best
    }

    fn traverse_from(
        &self,
        ray: &Ray,
        t_max: f64,
        root: usize,
        hit: &mut impl FnMut(usize, u32, f64) -> Option<f64>,
    ) -> Option<(f64, usize)> {
        // Recursive fallback for the (pathological) deep subtrees.
        let n = &self.nodes[root];
        n.bounds.hit(ray.origin, ray.dir.recip(), t_max)?;
        if n.count > 0 {
            let mut best = None;
            let mut t_max = t_max;
            let start = n.offset as usize;
            for slot in start..start + n.count as usize {
                if let Some(t) = hit(slot, self.order[slot], t_max) {
                    t_max = t;
                    best = Some((t, slot));
                }
            }
            return best;
        }
        let a = self.traverse_from(ray, t_max, root + 1, hit);
        let t2 = a.map_or(t_max, |a| a.0);
        self.traverse_from(ray, t2, n.offset as usize, hit).or(a)
    }
}

fn build_rec(
    bounds: &[Aabb],
    centers: &[DVec3],
    order: &mut [u32],
    first: usize,
    nodes: &mut Vec<Node>,
) {
    let me = nodes.len();
    let bb = order
        .iter()
        .fold(Aabb::EMPTY, |b, &i| b.union(bounds[i as usize]));
    nodes.push(Node {
        bounds: bb,
        offset: first as u32,
        count: order.len() as u16,
        axis: 0,
    });
    if order.len() <= LEAF_SIZE {
        return;
    }
    let cb = order
        .iter()
        .fold(Aabb::EMPTY, |b, &i| b.with_point(centers[i as usize]));
    let ext = cb.max - cb.min;
    // Best split over all axes and bin boundaries by SAH.
    let mut best: Option<(f64, usize, usize)> = None;
    for axis in 0..3 {
        if !(ext[axis] > 0.0) {
            continue;
        }
        let bin_of = |c: DVec3| {
            (((c[axis] - cb.min[axis]) / ext[axis] * BINS as f64) as usize).min(BINS - 1)
        };
        let mut bin_box = [Aabb::EMPTY; BINS];
        let mut bin_n = [0usize; BINS];
        for &i in order.iter() {
            let b = bin_of(centers[i as usize]);
            bin_box[b] = bin_box[b].union(bounds[i as usize]);
            bin_n[b] += 1;
        }
        let mut right_area = [0.0; BINS];
        let mut acc = Aabb::EMPTY;
        let mut acc_n = [0usize; BINS];
        let mut n = 0;
        for b in (1..BINS).rev() {
            acc = acc.union(bin_box[b]);
            n += bin_n[b];
            right_area[b] = acc.area();
            acc_n[b] = n;
        }
        let mut left = Aabb::EMPTY;
        let mut nl = 0;
        for b in 0..BINS - 1 {
            left = left.union(bin_box[b]);
            nl += bin_n[b];
            let nr = acc_n[b + 1];
            if nl == 0 || nr == 0 {
                continue;
            }
            let cost = left.area() * nl as f64 + right_area[b + 1] * nr as f64;
            if best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, b));
            }
        }
    }
    let leaf_cost = bb.area() * order.len() as f64;
    let (axis, mid) = match best {
        Some((cost, axis, b))
            if TRAVERSAL_COST * bb.area() + cost < leaf_cost || order.len() > u16::MAX as usize =>
        {
            let split = cb.min[axis] + ext[axis] * (b + 1) as f64 / BINS as f64;
            let mid = partition(order, |i| centers[i as usize][axis] < split);
            (axis, mid)
        }
        Some(_) => return,
        None => {
            // All centroids coincide: split in the middle by index if too big.
            if order.len() <= u16::MAX as usize {
                return;
            }
            (0, order.len() / 2)
        }
    };
    if mid == 0 || mid == order.len() {
        return;
    }
    let (l, r) = order.split_at_mut(mid);
    build_rec(bounds, centers, l, first, nodes);
    let right = nodes.len();
    build_rec(bounds, centers, r, first + mid, nodes);
    nodes[me].count = 0;
    nodes[me].offset = right as u32;
    nodes[me].axis = axis as u8;
}

/// Stable-enough in-place partition; returns the count of `true` elements.
fn partition(v: &mut [u32], pred: impl Fn(u32) -> bool) -> usize {
    let mut k = 0;
    for i in 0..v.len() {
        if pred(v[i]) {
            v.swap(i, k);
            k += 1;
        }
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;

    fn boxes(n: usize) -> Vec<Aabb> {
        (0..n)
            .map(|i| {
                let c = DVec3::new((i % 17) as f64, ((i / 17) % 13) as f64, (i / 221) as f64) * 1.5;
                Aabb {
                    min: c - 0.4,
                    max: c + 0.4,
                }
            })
            .collect()
    }

    #[test]
    fn traversal_finds_the_same_nearest_box_as_brute_force() {
        let b = boxes(2000);
        let bvh = Bvh::build(&b);
        assert!(bvh.node_count() > 100);
        let mut seen = vec![false; b.len()];
        for &i in bvh.leaf_order() {
            assert!(!seen[i as usize]);
            seen[i as usize] = true;
        }
        let mut state = 12345u32;
        let mut rnd = || {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (state >> 8) as f64 / (1u32 << 24) as f64
        };
        for _ in 0..300 {
            let o = DVec3::new(rnd() * 40.0 - 10.0, rnd() * 30.0 - 5.0, -10.0);
            let d = DVec3::new(rnd() - 0.5, rnd() - 0.5, 1.0);
            let ray = Ray::new(o, d);
            let inv = d.recip();
            let test = |i: u32, t_max: f64| b[i as usize].hit(o, inv, t_max).map(|h| h.0);
            let brute = (0..b.len() as u32)
                .filter_map(|i| test(i, f64::INFINITY))
                .fold(f64::INFINITY, f64::min);
            let got = bvh.traverse(&ray, f64::INFINITY, |_, i, t| test(i, t).filter(|&h| h < t));
            match got {
                Some((t, _)) => assert_eq!(t, brute),
                None => assert!(brute.is_infinite()),
            }
        }
    }

    #[test]
    fn empty_and_single() {
        let e = Bvh::build(&[]);
        assert!(e
            .traverse(&Ray::new(DVec3::ZERO, DVec3::Z), 1.0, |_, _, _| Some(0.5))
            .is_none());
        let one = Bvh::build(&boxes(1));
        assert_eq!(one.node_count(), 1);
    }
}
