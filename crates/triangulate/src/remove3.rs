//! Removing a vertex from the 3D mesh: the hole its star leaves is filled with the Delaunay
//! tetrahedralization of the star's link, restricted to the hole.
//!
//! Under a symbolic perturbation that depends on the points alone (ours ranks them
//! lexicographically), the tetrahedra of `DT(P \ {v})` inside the star of `v` are exactly the
//! tetrahedra of `DT(L)` inside it, `L` being the link's vertices, and every facet of the link is
//! a facet of both (O. Devillers and M. Teillaud, "Perturbations and vertex removal in a 3D
//! Delaunay triangulation", SODA 2003). The vertex at infinity is a vertex like the others here:
//! for a hull vertex the link contains it, and the ghost tetrahedra of `DT(L)` fill the part of
//! the hole outside the new hull.
//!
//! So: build `DT(L)` ([`crate::tri3::build_mesh`], its own small mesh with ghosts), find each
//! link facet in it with the same orientation (its tetrahedron on the hole's side), flood from
//! those tetrahedra without crossing link facets, and splice the flooded tetrahedra into the
//! hole.

use crate::Error;
use crate::mesh3::{FACET_OUT, GHOST, MAX_SLOTS, Mesh3, NONE};
use crate::tri3::{build_mesh, canonical_triangle};

impl Mesh3 {
    /// Removes vertex `v` (its point stays in `pts`, no longer a vertex). The vertex map must
    /// be maintained.
    ///
    /// # Errors
    ///
    /// [`Error::NotAVertex`] if `v` is not a vertex; [`Error::CannotRemove`] if the points left
    /// would span no volume; [`Error::TooManySimplices`] if the mesh would outgrow its slots.
    /// The mesh is unchanged after an error.
    pub(crate) fn remove_vertex(&mut self, v: u32) -> Result<(), Error> {
        self.remove_vertices(&[v])
    }

    /// Removes the vertices `removed` (sorted, distinct) at once: the hole is the union of their
    /// stars, and it is filled with the Delaunay tetrahedralization of the vertices left around
    /// it, restricted to it (for the same reason as for one vertex: the new tetrahedra inside
    /// the hole have their vertices among those and are Delaunay for them, and they tile the
    /// hole). The vertex map must be maintained.
    ///
    /// # Errors
    ///
    /// As [`Mesh3::remove_vertex`] (naming the first vertex for a [`Error::CannotRemove`]);
    /// several vertices on the hull whose neighbours left lie in a plane cannot be removed at
    /// once. The mesh is unchanged after an error.
    pub(crate) fn remove_vertices(&mut self, removed: &[u32]) -> Result<(), Error> {
        let Some(&v) = removed.first() else {
            return Ok(());
        };
        debug_assert!(removed.windows(2).all(|w| w[0] < w[1]));
        let is_removed = |x: u32| removed.binary_search(&x).is_ok();
        // The hole: the tetrahedra holding a removed vertex (each vertex's star, walked across
        // the facets that hold it); its boundary facets, each seen from outside its hole
        // tetrahedron, with the packed tetrahedron beyond it.
        let mut star: Vec<u32> = Vec::new();
        for &w in removed {
            let not_a_vertex = Error::NotAVertex { vertex: w };
            let Some(&t0) = self.vt.get(w as usize) else {
                return Err(not_a_vertex);
            };
            if t0 == NONE || !self.is_alive(t0) || !self.tets[t0 as usize].v().contains(&w) {
                return Err(not_a_vertex);
            }
            // w's star, walked across the facets that hold w.
            let mut ring = vec![t0];
            let mut i = 0;
            while let Some(&t) = ring.get(i) {
                i += 1;
                let tv = self.tets[t as usize].v();
                let n = self.tets[t as usize].n();
                for k in 0..4 {
                    let u = n[k] >> 2;
                    if tv[k] != w && !ring.contains(&u) {
                        ring.push(u);
                    }
                }
            }
            star.extend(ring);
        }
        star.sort_unstable();
        star.dedup();
        let mut link_keys: Vec<([u32; 3], u32)> = Vec::new();
        for &t in &star {
            let tv = self.tets[t as usize].v();
            let n = self.tets[t as usize].n();
            for k in 0..4 {
                if star.binary_search(&(n[k] >> 2)).is_err() {
                    link_keys.push((canonical_triangle(FACET_OUT[k].map(|x| tv[x])), n[k]));
                }
            }
        }
        let cannot = |reason: &'static str| Error::CannotRemove { vertex: v, reason };
        link_keys.sort_unstable();
        let mut around: Vec<u32> = star
            .iter()
            .flat_map(|&t| self.tets[t as usize].v())
            .filter(|&x| !is_removed(x) && x != GHOST)
            .collect();
        around.sort_unstable();
        around.dedup();
        let points: Vec<[f64; 3]> = around.iter().map(|&x| self.pts[x as usize]).collect();
        let on_hull = star.iter().any(|&t| self.is_ghost(t));
        let fill = match build_mesh(&points) {
            Ok(small) => {
                let big = |s: u32| {
                    if s == GHOST {
                        GHOST
                    } else {
                        around[small.order[s as usize] as usize]
                    }
                };
                if link_keys.is_empty() {
                    // The hole is the whole mesh: the points left make all of it.
                    (0..small.mesh.slots() as u32)
                        .filter(|&t| small.mesh.is_alive(t))
                        .map(|t| small.mesh.tets[t as usize].v().map(&big))
                        .collect()
                } else {
                    flood_inside(&small.mesh, big, &link_keys)
                        .ok_or(cannot("its link is not closed in the link's triangulation"))?
                }
            }
            // A hull vertex over a flat disc of link facets: the disc becomes hull.
            Err(_) if on_hull && removed.len() == 1 => link_keys
                .iter()
                .filter(|(f, _)| !f.contains(&GHOST))
                .map(|&([a, b, c], _)| [a, c, b, GHOST])
                .collect(),
            Err(_) => return Err(cannot("the points around it lie in a plane or on a line")),
        };
        let finite_star = star.iter().filter(|&&t| !self.is_ghost(t)).count();
        let finite_fill = fill.iter().filter(|t| t[3] != GHOST).count();
        if self.finite_count() - finite_star + finite_fill == 0 {
            return Err(cannot("the points left lie in a plane"));
        }
        // Neighbours: across a link facet, the tetrahedron beyond it; across any other facet
        // of the fill, the fill tetrahedron that has it reversed.
        let mut faces: Vec<([u32; 3], u32)> = Vec::with_capacity(4 * fill.len());
        for (f, tv) in fill.iter().enumerate() {
            for (k, facet) in FACET_OUT.iter().enumerate() {
                faces.push((
                    canonical_triangle(facet.map(|j| tv[j])),
                    ((f as u32) << 2) | k as u32,
                ));
            }
        }
        faces.sort_unstable();
        let mut across: Vec<[Across; 4]> = vec![[Across::Fill(0); 4]; fill.len()];
        let mut link_used = 0;
        for &(key, at) in &faces {
            let (f, k) = ((at >> 2) as usize, (at & 3) as usize);
            across[f][k] = if let Ok(j) = link_keys.binary_search_by(|e| e.0.cmp(&key)) {
                link_used += 1;
                Across::Outside(link_keys[j].1)
            } else {
                let rev = canonical_triangle([key[0], key[2], key[1]]);
                match faces.binary_search_by(|e| e.0.cmp(&rev)) {
                    Ok(j) => Across::Fill(faces[j].1),
                    Err(_) => return Err(cannot("the fill of its hole is not closed")),
                }
            };
        }
        if link_used != link_keys.len() {
            return Err(cannot("the fill of its hole does not meet its whole link"));
        }
        let fresh = fill.len().saturating_sub(star.len() + self.free_len());
        if self.slots() + fresh > MAX_SLOTS {
            return Err(Error::TooManySimplices { max: MAX_SLOTS });
        }
        for &t in &star {
            self.release(t);
        }
        self.created.clear();
        for &tv in &fill {
            let nt = self.alloc(tv);
            self.created.push(nt);
        }
        for (f, sides) in across.iter().enumerate() {
            let nt = self.created[f];
            for (k, side) in sides.iter().enumerate() {
                match *side {
                    Across::Outside(o) => {
                        self.tets[nt as usize].set_n(k, o);
                        self.tets[(o >> 2) as usize].set_n((o & 3) as usize, (nt << 2) | k as u32);
                    }
                    Across::Fill(at) => {
                        let u = self.created[(at >> 2) as usize];
                        self.tets[nt as usize].set_n(k, (u << 2) | (at & 3));
                    }
                }
            }
            for x in fill[f] {
                if x != GHOST {
                    self.vt[x as usize] = nt;
                }
            }
        }
        for &w in removed {
            self.vt[w as usize] = NONE;
        }
        if let Some(&t) = self.created.iter().find(|&&t| !self.is_ghost(t)) {
            self.set_last(t);
        }
        Ok(())
    }
}

/// What lies across a facet of a fill tetrahedron.
#[derive(Debug, Clone, Copy)]
enum Across {
    /// The packed tetrahedron beyond a link facet.
    Outside(u32),
    /// Fill tetrahedron `at >> 2`, its facet `at & 3`.
    Fill(u32),
}

/// The tetrahedra of `small` (the link's triangulation, vertex ids mapped by `big`) inside the
/// link `link_keys`: those on the inner side of a link facet, flooded without crossing link
/// facets. `None` if a link facet is missing or the flood crosses the link.
fn flood_inside(
    small: &Mesh3,
    big: impl Fn(u32) -> u32,
    link_keys: &[([u32; 3], u32)],
) -> Option<Vec<[u32; 4]>> {
    let mapped: Vec<[u32; 4]> = (0..small.slots() as u32)
        .map(|t| {
            if small.is_alive(t) {
                small.tets[t as usize].v().map(&big)
            } else {
                [NONE; 4]
            }
        })
        .collect();
    let is_link = |t: u32, k: usize| {
        let tv = mapped[t as usize];
        let key = canonical_triangle(FACET_OUT[k].map(|j| tv[j]));
        link_keys.binary_search_by(|e| e.0.cmp(&key)).is_ok()
    };
    let mut taken = vec![false; small.slots()];
    let mut fill: Vec<u32> = Vec::new();
    for t in 0..small.slots() as u32 {
        if small.is_alive(t) && (0..4).any(|k| is_link(t, k)) && !taken[t as usize] {
            taken[t as usize] = true;
            fill.push(t);
        }
    }
    // Only the tetrahedra on the inner side of link facets: a facet of the link's
    // triangulation with the link facet's orientation seen from outside it.
    let mut i = 0;
    while let Some(&t) = fill.get(i) {
        i += 1;
        let n = small.tets[t as usize].n();
        for k in 0..4 {
            let u = n[k] >> 2;
            if !is_link(t, k) && !taken[u as usize] {
                taken[u as usize] = true;
                fill.push(u);
            }
        }
    }
    // Closed: across every link facet lies a tetrahedron outside the fill.
    for &t in &fill {
        let n = small.tets[t as usize].n();
        if (0..4).any(|k| is_link(t, k) && taken[(n[k] >> 2) as usize]) {
            return None;
        }
    }
    Some(fill.into_iter().map(|t| mapped[t as usize]).collect())
}
