//! The monitor's scene graph: full (`RSG`) and difference (`RDS`) updates,
//! parsed by a small byte scanner (protocol.md §9).
//!
//! A full update lists every node as `(nd KIND props... children...)`; a
//! difference update repeats the same tree in the same order, with `(nd)` for
//! a node (and its subtree) that did not change and `(nd (SLT ..) ...)` for
//! one whose transform did. Transforms are 4x4 column-major matrices
//! (`SLT m0..m15`, translation `m12..m14`) relative to the parent.
//!
//! What the trainer needs from the graph is small: the ball (the transform
//! whose child mesh loads `models/soccerball.obj`) and every robot's torso
//! (the body transform above the `models/naobody*.obj` mesh, named by its
//! materials `matLeft`/`matRight`, `matNum<N>`, `matType<N>`, as
//! `shared/tools/monitor_truth.py` does). So after a full update the graph
//! marks the nodes on the paths from the root to those transforms as
//! *tracked*, and a difference update parses the 16 floats of tracked nodes
//! only; every other `SLT` is skipped by scanning for its `)`. That keeps the
//! per-update cost to a byte scan plus a few dozen floats, which matters: the
//! stream comes every second cycle and the bench process also runs players.

use nalgebra::{Matrix4, Vector3};

use crate::protocol::number::{parse_f64, parse_u32};
use crate::protocol::Side;

/// Nesting deeper than this is refused (a hostile or broken stream must not
/// overflow the stack). The real graph is about 10 levels deep.
const MAX_DEPTH: usize = 64;

/// The ball mesh (protocol.md §9).
pub const BALL_MESH: &[u8] = b"models/soccerball.obj";

/// The foot meshes, left and right (`rsg/agent/nao/naoleg.rsg`): each is
/// loaded directly under its foot body's transform.
pub const FOOT_MESHES: [&[u8]; 2] = [b"models/lfoot.obj", b"models/rfoot.obj"];

/// The middle of a foot box's front lower edge in its body frame, m
/// (`naoleg.rsg`: the box is 0.08 x 0.16 x 0.02 m, its length along y;
/// type 4's feet are shorter and carry a toe body, so there it is 1.8 cm
/// past the foot's front).
pub const TOE_EDGE: [f64; 3] = [0.0, 0.08, -0.01];

/// Why an update could not be applied.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SceneError {
    #[error("syntax error at byte {0}")]
    Syntax(usize),
    #[error("nesting deeper than {MAX_DEPTH} at byte {0}")]
    TooDeep(usize),
    #[error("difference update does not match the scene at byte {0}")]
    Mismatch(usize),
    #[error("bad number at byte {0}")]
    Number(usize),
    #[error("difference update before any full update")]
    NoScene,
}

/// What a torso's materials say about its robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct AgentTag {
    pub side: Option<Side>,
    pub unum: Option<u8>,
    pub robot_type: Option<u8>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Tag {
    None,
    Ball,
    Torso(AgentTag),
    /// A foot mesh (`models/lfoot.obj`, `models/rfoot.obj`): left or not.
    Foot(bool),
}

#[derive(Debug, Clone)]
struct Node {
    parent: usize,
    children: Vec<usize>,
    slt: Option<[f64; 16]>,
    tag: Tag,
    tracked: bool,
}

/// A torso found in the graph: the body transform's node and its tag.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TorsoRef {
    pub node: usize,
    pub tag: AgentTag,
}

/// The scene graph as far as the trainer needs it.
#[derive(Debug, Clone, Default)]
pub struct SceneGraph {
    /// Node 0 is a virtual root holding the top-level nodes.
    nodes: Vec<Node>,
    ball: Option<usize>,
    torsos: Vec<TorsoRef>,
    /// Foot body transforms and whether each is a left foot.
    feet: Vec<(usize, bool)>,
    /// Whether a full update has been applied and no diff failed since.
    valid: bool,
}

/// A byte cursor over one message.
pub(crate) struct Cursor<'a> {
    s: &'a [u8],
    pub(crate) i: usize,
}

impl<'a> Cursor<'a> {
    pub(crate) fn new(s: &'a [u8]) -> Cursor<'a> {
        Cursor { s, i: 0 }
    }

    pub(crate) fn skip_ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }

    /// The next non-space byte, not consumed.
    pub(crate) fn peek(&mut self) -> Option<u8> {
        self.skip_ws();
        self.s.get(self.i).copied()
    }

    pub(crate) fn expect(&mut self, c: u8) -> Result<(), SceneError> {
        if self.peek() == Some(c) {
            self.i += 1;
            Ok(())
        } else {
            Err(SceneError::Syntax(self.i))
        }
    }

    /// An atom: bytes up to a space or parenthesis. Empty at a parenthesis.
    pub(crate) fn atom(&mut self) -> &'a [u8] {
        self.skip_ws();
        let start = self.i;
        while self.i < self.s.len() {
            let c = self.s[self.i];
            if c == b'(' || c == b')' || c.is_ascii_whitespace() {
                break;
            }
            self.i += 1;
        }
        &self.s[start..self.i]
    }

    /// Skips to just after the `)` closing a list whose `(` was consumed.
    pub(crate) fn skip_rest_of_list(&mut self) -> Result<(), SceneError> {
        let mut depth = 1usize;
        while self.i < self.s.len() {
            match self.s[self.i] {
                b'(' => depth += 1,
                b')' => {
                    depth -= 1;
                    if depth == 0 {
                        self.i += 1;
                        return Ok(());
                    }
                }
                _ => {}
            }
            self.i += 1;
        }
        Err(SceneError::Syntax(self.i))
    }

    pub(crate) fn number(&mut self) -> Result<f64, SceneError> {
        let at = self.i;
        parse_f64(self.atom()).ok_or(SceneError::Number(at))
    }

    /// Steps into the next sub-list of the list being read: `Some(name)`
    /// after its `(name`, `None` after the list's own closing `)`. Bare atoms
    /// between sub-lists (a node's kind: TRF, SMN, ...) are skipped when
    /// `atoms`, a syntax error otherwise.
    pub(crate) fn next_list(&mut self, atoms: bool) -> Result<Option<&'a [u8]>, SceneError> {
        loop {
            match self.peek() {
                Some(b')') => {
                    self.i += 1;
                    return Ok(None);
                }
                Some(b'(') => {
                    self.i += 1;
                    return Ok(Some(self.atom()));
                }
                Some(_) if atoms => {
                    if self.atom().is_empty() {
                        return Err(SceneError::Syntax(self.i));
                    }
                }
                _ => return Err(SceneError::Syntax(self.i)),
            }
        }
    }

    /// The 16 values of an `SLT` whose name was consumed, and its `)`.
    fn matrix(&mut self) -> Result<[f64; 16], SceneError> {
        let mut m = [0.0; 16];
        for v in &mut m {
            *v = self.number()?;
        }
        self.expect(b')')?;
        Ok(m)
    }
}

fn tag_of_mesh(mesh: &[u8], materials: &[&[u8]]) -> Tag {
    if mesh == BALL_MESH {
        return Tag::Ball;
    }
    if mesh == FOOT_MESHES[0] || mesh == FOOT_MESHES[1] {
        return Tag::Foot(mesh == FOOT_MESHES[0]);
    }
    let is_torso = mesh.starts_with(b"models/naobody") && mesh.ends_with(b".obj");
    if !is_torso {
        return Tag::None;
    }
    // the type is in the mesh name (naobody<T>.obj); the matType<T>
    // material, where present, says the same (type 4 bodies lack it)
    let mut tag = AgentTag {
        robot_type: mesh
            .strip_prefix(b"models/naobody")
            .and_then(|r| r.strip_suffix(b".obj"))
            .and_then(parse_u32)
            .and_then(|n| u8::try_from(n).ok()),
        ..AgentTag::default()
    };
    for m in materials {
        match *m {
            b"matLeft" => tag.side = Some(Side::Left),
            b"matRight" => tag.side = Some(Side::Right),
            _ => {
                if let Some(n) = m.strip_prefix(b"matNum") {
                    tag.unum = parse_u32(n).and_then(|n| u8::try_from(n).ok());
                } else if let Some(n) = m.strip_prefix(b"matType") {
                    tag.robot_type = parse_u32(n).and_then(|n| u8::try_from(n).ok());
                }
            }
        }
    }
    Tag::Torso(tag)
}

impl SceneGraph {
    pub fn new() -> SceneGraph {
        SceneGraph::default()
    }

    /// Whether the graph holds a usable scene.
    pub fn is_valid(&self) -> bool {
        self.valid
    }

    /// Drops the scene until the next full update (after a lost message,
    /// later differences would apply to a stale scene).
    pub fn invalidate(&mut self) {
        self.valid = false;
    }

    pub fn node_count(&self) -> usize {
        self.nodes.len().saturating_sub(1)
    }

    /// Replaces the graph by the full scene `( (nd ..) (nd ..) ... )` that
    /// starts at the cursor.
    pub(crate) fn apply_full(&mut self, c: &mut Cursor<'_>) -> Result<(), SceneError> {
        self.valid = false;
        self.nodes.clear();
        self.ball = None;
        self.torsos.clear();
        self.feet.clear();
        self.nodes.push(Node {
            parent: 0,
            children: Vec::new(),
            slt: None,
            tag: Tag::None,
            tracked: true,
        });
        c.expect(b'(')?;
        while let Some(name) = c.next_list(false)? {
            if name == b"nd" {
                self.full_node(c, 0, 1)?;
            } else {
                c.skip_rest_of_list()?;
            }
        }
        self.index();
        self.valid = true;
        Ok(())
    }

    /// Parses one node whose `(nd` was consumed, as a child of `parent`.
    fn full_node(
        &mut self,
        c: &mut Cursor<'_>,
        parent: usize,
        depth: usize,
    ) -> Result<(), SceneError> {
        if depth > MAX_DEPTH {
            return Err(SceneError::TooDeep(c.i));
        }
        let id = self.nodes.len();
        self.nodes.push(Node {
            parent,
            children: Vec::new(),
            slt: None,
            tag: Tag::None,
            tracked: false,
        });
        self.nodes[parent].children.push(id);
        let mut mesh: &[u8] = b"";
        let mut materials: smallvec::SmallVec<[&[u8]; 6]> = smallvec::SmallVec::new();
        // bare atoms are the node's kind (TRF, StaticMesh, SMN, Light, ...)
        while let Some(name) = c.next_list(true)? {
            match name {
                b"nd" => self.full_node(c, id, depth + 1)?,
                b"SLT" => self.nodes[id].slt = Some(c.matrix()?),
                b"load" => {
                    mesh = c.atom();
                    c.skip_rest_of_list()?;
                }
                b"resetMaterials" => {
                    materials.clear();
                    loop {
                        let m = c.atom();
                        if m.is_empty() {
                            break;
                        }
                        materials.push(m);
                    }
                    c.skip_rest_of_list()?;
                }
                _ => c.skip_rest_of_list()?,
            }
        }
        if !mesh.is_empty() {
            self.nodes[id].tag = tag_of_mesh(mesh, &materials);
        }
        Ok(())
    }

    /// Finds the ball and torso transforms and marks their paths tracked.
    fn index(&mut self) {
        self.ball = None;
        self.torsos.clear();
        self.feet.clear();
        for n in &mut self.nodes {
            n.tracked = false;
        }
        if let Some(root) = self.nodes.first_mut() {
            root.tracked = true;
        }
        for id in 1..self.nodes.len() {
            let (target, tag) = match self.nodes[id].tag {
                Tag::None => continue,
                // the ball's transform is the mesh's parent
                Tag::Ball => (self.nodes[id].parent, None),
                Tag::Foot(left) => {
                    let target = self.nodes[id].parent;
                    if target == 0 {
                        continue;
                    }
                    self.feet.push((target, left));
                    self.track(target);
                    continue;
                }
                // mesh <- fixed mesh rotation <- the torso body transform
                Tag::Torso(t) => {
                    let mesh_trf = self.nodes[id].parent;
                    (self.nodes[mesh_trf].parent, Some(t))
                }
            };
            if target == 0 {
                continue;
            }
            match tag {
                None => {
                    if self.ball.is_none() {
                        self.ball = Some(target);
                    }
                }
                Some(tag) => self.torsos.push(TorsoRef { node: target, tag }),
            }
            self.track(target);
        }
    }

    /// Marks the path from the root to `node` tracked.
    fn track(&mut self, node: usize) {
        let mut k = node;
        while k != 0 && !self.nodes[k].tracked {
            self.nodes[k].tracked = true;
            k = self.nodes[k].parent;
        }
    }

    /// Applies the difference scene that starts at the cursor. On error the
    /// graph is marked invalid until the next full update.
    pub(crate) fn apply_diff(&mut self, c: &mut Cursor<'_>) -> Result<(), SceneError> {
        if !self.valid {
            return Err(SceneError::NoScene);
        }
        let r = self.diff_children(c, 0, 0);
        if r.is_err() {
            self.valid = false;
        }
        r
    }

    /// Applies `(nd ..)`* then `)` to the children of `parent`; the list's
    /// `(` was consumed (for the root: expected here).
    fn diff_children(
        &mut self,
        c: &mut Cursor<'_>,
        parent: usize,
        depth: usize,
    ) -> Result<(), SceneError> {
        if depth > MAX_DEPTH {
            return Err(SceneError::TooDeep(c.i));
        }
        if parent == 0 {
            c.expect(b'(')?;
        }
        let mut k = 0usize;
        let mut retag = false;
        while let Some(name) = c.next_list(true)? {
            match name {
                b"nd" => {
                    let child = *self.nodes[parent]
                        .children
                        .get(k)
                        .ok_or(SceneError::Mismatch(c.i))?;
                    k += 1;
                    self.diff_children(c, child, depth + 1)?;
                }
                b"SLT" if parent != 0 => {
                    if self.nodes[parent].tracked {
                        self.nodes[parent].slt = Some(c.matrix()?);
                    } else {
                        c.skip_rest_of_list()?;
                    }
                }
                b"load" | b"resetMaterials" => {
                    // a mesh or its materials changed: rare, and it may move
                    // a tracked object; a full update is the safe way to
                    // learn it
                    retag = true;
                    c.skip_rest_of_list()?;
                }
                _ => c.skip_rest_of_list()?,
            }
        }
        if retag {
            return Err(SceneError::Mismatch(c.i));
        }
        Ok(())
    }

    /// The world transform of a node: the product of the transforms from the
    /// root down to it.
    pub fn world(&self, node: usize) -> Option<Matrix4<f64>> {
        if node == 0 || node >= self.nodes.len() {
            return None;
        }
        let mut m = Matrix4::identity();
        let mut k = node;
        while k != 0 {
            if let Some(slt) = &self.nodes[k].slt {
                m = Matrix4::from_column_slice(slt) * m;
            }
            k = self.nodes[k].parent;
        }
        Some(m)
    }

    /// The ball's centre in global coordinates.
    pub fn ball(&self) -> Option<Vector3<f64>> {
        if !self.valid {
            return None;
        }
        self.position(self.ball?)
    }

    /// The origin of `node`'s transform in global coordinates.
    fn position(&self, node: usize) -> Option<Vector3<f64>> {
        let m = self.world(node)?;
        Some(Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]))
    }

    /// Every foot's body centre in global coordinates, and whether it is a
    /// left foot (all robots'; for skill benches with one robot).
    pub fn feet(&self) -> Vec<(bool, Vector3<f64>)> {
        self.foot_points(Vector3::zeros())
    }

    /// Every foot body's point `local` (its body frame: x right, y
    /// forward, z up, m) in global coordinates, and whether it is a left
    /// foot: with [`TOE_EDGE`], where the front edge of the sole is, the
    /// part of a kick that meets the ball.
    pub fn foot_points(&self, local: Vector3<f64>) -> Vec<(bool, Vector3<f64>)> {
        if !self.valid {
            return Vec::new();
        }
        self.feet
            .iter()
            .filter_map(|&(node, left)| {
                let m = self.world(node)?;
                let p = m * nalgebra::Vector4::new(local.x, local.y, local.z, 1.0);
                Some((left, p.xyz()))
            })
            .collect()
    }

    /// The torsos found by the last full update.
    pub fn torsos(&self) -> &[TorsoRef] {
        if self.valid {
            &self.torsos
        } else {
            &[]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FULL: &[u8] = b"((nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1)(nd Light (setDiffuse 1 1 1 1)))\
(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 1.5 -2 0.042 1)(nd StaticMesh (setVisible 1) (load models/soccerball.obj) (sSc 0.042 0.042 0.042)(resetMaterials soccerball_rcs-soccerball.png)))\
(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1)(nd TRF (SLT 0 -1 0 0 1 0 0 0 0 0 1 0 -3 1 0.4 1)\
(nd TRF (SLT -1 0 0 0 0 0 1 0 0 1 0 0 0 0 0 1)(nd StaticMesh (load models/naobody4.obj) (resetMaterials matNum9 matLeft matType4 naowhite))))))";

    fn full() -> SceneGraph {
        let mut g = SceneGraph::new();
        g.apply_full(&mut Cursor::new(FULL)).unwrap();
        g
    }

    /// Foot meshes sit directly under their body transforms: both feet are
    /// found, told left from right, placed in global coordinates and kept
    /// up to date by difference updates (a node that is not a foot is not).
    #[test]
    fn feet_are_found_and_tracked() {
        let full = b"((nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 1 2 0 1)\
(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 0.1 0.05 0.02 1)(nd StaticMesh (load models/lfoot.obj)))\
(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 0.1 -0.05 0.02 1)(nd StaticMesh (load models/rfoot.obj)))\
(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 0.3 0 0.1 1)(nd StaticMesh (load models/lthigh.obj)))))";
        let mut g = SceneGraph::new();
        g.apply_full(&mut Cursor::new(full)).unwrap();
        let feet = g.feet();
        assert_eq!(feet.len(), 2);
        assert_eq!(feet[0], (true, Vector3::new(1.1, 2.05, 0.02)));
        assert_eq!(feet[1], (false, Vector3::new(1.1, 1.95, 0.02)));
        let diff = b"((nd (nd (SLT 1 0 0 0 0 1 0 0 0 0 1 0 0.2 0.05 0.03 1)) (nd) (nd)))";
        g.apply_diff(&mut Cursor::new(diff)).unwrap();
        let feet = g.feet();
        assert!(
            (feet[0].1 - Vector3::new(1.2, 2.05, 0.03)).norm() < 1e-12,
            "{feet:?}"
        );
        assert_eq!(feet[1], (false, Vector3::new(1.1, 1.95, 0.02)));
        g.invalidate();
        assert!(g.feet().is_empty());
    }

    /// A foot's point goes through its body's rotation: a foot turned a
    /// quarter turn (its forward y along global -x) has its toe edge
    /// 8 cm toward -x of its centre and 1 cm under it.
    #[test]
    fn foot_points_follow_the_foot_rotation() {
        let full = b"((nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1)\
(nd TRF (SLT 0 1 0 0 -1 0 0 0 0 0 1 0 0.5 0.2 0.02 1)(nd StaticMesh (load models/rfoot.obj)))))";
        let mut g = SceneGraph::new();
        g.apply_full(&mut Cursor::new(full)).unwrap();
        let toe = g.foot_points(Vector3::from(TOE_EDGE));
        assert_eq!(toe.len(), 1);
        assert!(!toe[0].0);
        assert!(
            (toe[0].1 - Vector3::new(0.42, 0.2, 0.01)).norm() < 1e-12,
            "{toe:?}"
        );
        g.invalidate();
        assert!(g.foot_points(Vector3::from(TOE_EDGE)).is_empty());
    }

    #[test]
    fn full_update_finds_ball_and_torso() {
        let g = full();
        assert_eq!(g.ball(), Some(Vector3::new(1.5, -2.0, 0.042)));
        let t = g.torsos();
        assert_eq!(t.len(), 1);
        assert_eq!(
            t[0].tag,
            AgentTag {
                side: Some(Side::Left),
                unum: Some(9),
                robot_type: Some(4)
            }
        );
        let m = g.world(t[0].node).unwrap();
        assert_eq!((m[(0, 3)], m[(1, 3)], m[(2, 3)]), (-3.0, 1.0, 0.4));
        // column-major: the body's local +y (forward) is the second column
        assert_eq!((m[(0, 1)], m[(1, 1)]), (1.0, 0.0));
    }

    #[test]
    fn diff_updates_tracked_nodes_and_keeps_unchanged_ones() {
        let mut g = full();
        let diff = b"((nd)(nd (SLT 1 0 0 0 0 1 0 0 0 0 1 0 2 3 0.5 1)(nd StaticMesh))(nd(nd)))";
        g.apply_diff(&mut Cursor::new(diff)).unwrap();
        assert_eq!(g.ball(), Some(Vector3::new(2.0, 3.0, 0.5)));
        let m = g.world(g.torsos()[0].node).unwrap();
        assert_eq!(m[(0, 3)], -3.0);
    }

    #[test]
    fn diff_with_more_nodes_than_the_scene_is_a_mismatch() {
        let mut g = full();
        let diff = b"((nd)(nd)(nd)(nd))";
        assert!(matches!(
            g.apply_diff(&mut Cursor::new(diff)),
            Err(SceneError::Mismatch(_))
        ));
        assert!(!g.is_valid());
        assert_eq!(g.ball(), None);
        assert!(matches!(
            g.apply_diff(&mut Cursor::new(b"((nd))")),
            Err(SceneError::NoScene)
        ));
    }

    #[test]
    fn broken_input_is_an_error_not_a_panic() {
        for bad in [
            &b""[..],
            b"(",
            b"((nd TRF (SLT 1 2 3)))",
            b"((nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 x 0 0 1)))",
            b"((nd TRF",
            b"((nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 7)))",
        ] {
            let mut g = SceneGraph::new();
            assert!(g.apply_full(&mut Cursor::new(bad)).is_err(), "{bad:?}");
        }
        let deep: Vec<u8> = std::iter::once(b'(')
            .chain(std::iter::repeat_n(b"(nd ".iter().copied(), 100).flatten())
            .chain(std::iter::repeat_n(b')', 101))
            .collect();
        assert!(matches!(
            SceneGraph::new().apply_full(&mut Cursor::new(&deep)),
            Err(SceneError::TooDeep(_))
        ));
    }

    #[test]
    fn a_changed_material_in_a_diff_asks_for_a_full_update() {
        let mut g = full();
        let diff = b"((nd)(nd)(nd(nd(nd(nd StaticMesh (resetMaterials matNum3 matRight))))))";
        assert!(g.apply_diff(&mut Cursor::new(diff)).is_err());
        assert!(!g.is_valid());
    }
}
