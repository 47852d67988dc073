//! A small safe binding to Chipmunk 7.0.3, gym_pusht's physics engine (pymunk wraps it).
//!
//! This module is the only place in pushbench with `unsafe` code. A [`Space`] owns every body
//! and shape created through it and frees them on drop. Bodies and shapes are created first
//! and added later, exactly as pymunk lets gym_pusht do it, because the order of creation,
//! property setting and insertion decides contact order and therefore results at walls.

mod ffi;

use std::cell::Cell;
use std::os::raw::{c_int, c_void};
use std::ptr::NonNull;
use std::sync::Once;

/// Index of a body created through a [`Space`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct BodyId(usize);

/// Index of a shape created through a [`Space`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ShapeId(usize);

/// An RGBA colour as pymunk's `SpaceDebugColor` carries it (components 0–255 as floats).
pub type DebugColor = [f32; 4];

/// One call that `cpSpaceDebugDraw` makes, in the order it makes them.
#[derive(Debug, Clone, PartialEq)]
pub enum DebugDrawCall {
    /// `drawCircle(pos, angle, radius, outline, fill)`.
    Circle {
        center: [f64; 2],
        angle: f64,
        radius: f64,
        outline: DebugColor,
        fill: DebugColor,
    },
    /// `drawSegment(a, b, color)` (collision points are drawn this way).
    Segment {
        a: [f64; 2],
        b: [f64; 2],
        color: DebugColor,
    },
    /// `drawFatSegment(a, b, radius, outline, fill)`.
    FatSegment {
        a: [f64; 2],
        b: [f64; 2],
        radius: f64,
        outline: DebugColor,
        fill: DebugColor,
    },
    /// `drawPolygon(verts, radius, outline, fill)`, world coordinates.
    Polygon {
        verts: Vec<[f64; 2]>,
        radius: f64,
        outline: DebugColor,
        fill: DebugColor,
    },
    /// `drawDot(size, pos, color)`.
    Dot {
        size: f64,
        pos: [f64; 2],
        color: DebugColor,
    },
}

struct BodyEntry {
    ptr: NonNull<ffi::cpBody>,
    added: bool,
}

struct ShapeEntry {
    ptr: NonNull<ffi::cpShape>,
    added: bool,
}

/// A Chipmunk space with the bodies and shapes made for it.
pub struct Space {
    ptr: NonNull<ffi::cpSpace>,
    bodies: Vec<BodyEntry>,
    shapes: Vec<ShapeEntry>,
    /// Contact points counted by post-solve handlers (gym_pusht's `n_contact_points`).
    /// Boxed so its address is stable for Chipmunk's `userData` pointer.
    contact_points: Box<Cell<u64>>,
}

// SAFETY: a Space and everything it owns is only reachable through `&mut self`/`&self` of this
// value; Chipmunk keeps no thread-local or global state apart from the one-time debug banner,
// which `Space::new` guards with a `Once`. Moving the whole space to another thread is sound.
unsafe impl Send for Space {}

static BANNER: Once = Once::new();

fn v(p: [f64; 2]) -> ffi::cpVect {
    ffi::cpVect { x: p[0], y: p[1] }
}

fn a(p: ffi::cpVect) -> [f64; 2] {
    [p.x, p.y]
}

/// Creates a space with stdout pointed at /dev/null the first time, so the one-time banner of
/// a debug build of Chipmunk (Debian's `libchipmunk.so`, which build.rs links when the source
/// is missing) never reaches pushbench's JSON output. The `-DNDEBUG` build prints none.
fn new_space_quietly() -> *mut ffi::cpSpace {
    let mut space = std::ptr::null_mut();
    BANNER.call_once(|| {
        use std::io::Write;
        let _ = std::io::stdout().flush();
        // SAFETY: plain POSIX calls on valid descriptors; fflush(NULL) flushes every C stream.
        unsafe {
            libc::fflush(std::ptr::null_mut());
            let saved = libc::dup(1);
            let null = libc::open(c"/dev/null".as_ptr(), libc::O_WRONLY);
            if saved >= 0 && null >= 0 {
                libc::dup2(null, 1);
                space = ffi::cpSpaceNew();
                libc::fflush(std::ptr::null_mut());
                libc::dup2(saved, 1);
            } else {
                space = ffi::cpSpaceNew();
            }
            if null >= 0 {
                libc::close(null);
            }
            if saved >= 0 {
                libc::close(saved);
            }
        }
    });
    if space.is_null() {
        // SAFETY: cpSpaceNew has no preconditions.
        space = unsafe { ffi::cpSpaceNew() };
    }
    space
}

unsafe extern "C" fn count_post_solve(
    arb: *mut ffi::cpArbiter,
    _space: *mut ffi::cpSpace,
    data: *mut c_void,
) {
    // SAFETY: `data` is the `Cell<u64>` boxed in the Space that owns this handler, alive for
    // as long as the space; Chipmunk passes a valid arbiter.
    unsafe {
        let counter = &*(data as *const Cell<u64>);
        counter.set(counter.get() + ffi::cpArbiterGetCount(arb) as u64);
    }
}

impl Space {
    /// `cpSpaceNew()`: an empty space with Chipmunk's defaults (10 iterations, collision slop 0.1).
    pub fn new() -> Self {
        let ptr = NonNull::new(new_space_quietly()).expect("cpSpaceNew returned null");
        Space {
            ptr,
            bodies: Vec::new(),
            shapes: Vec::new(),
            contact_points: Box::new(Cell::new(0)),
        }
    }

    /// `cpSpaceSetGravity`, px/s².
    pub fn set_gravity(&mut self, g: [f64; 2]) {
        // SAFETY: valid space pointer owned by self.
        unsafe { ffi::cpSpaceSetGravity(self.ptr.as_ptr(), v(g)) }
    }

    /// `cpSpaceSetDamping`: the fraction of velocity kept per second (0 = none kept).
    pub fn set_damping(&mut self, damping: f64) {
        // SAFETY: valid space pointer owned by self.
        unsafe { ffi::cpSpaceSetDamping(self.ptr.as_ptr(), damping) }
    }

    /// `cpSpaceStep(dt)`, s.
    pub fn step(&mut self, dt: f64) {
        // SAFETY: valid space; every body/shape in it is owned by self and alive.
        unsafe { ffi::cpSpaceStep(self.ptr.as_ptr(), dt) }
    }

    fn push_body(&mut self, ptr: *mut ffi::cpBody) -> BodyId {
        let ptr = NonNull::new(ptr).expect("Chipmunk returned a null body");
        self.bodies.push(BodyEntry { ptr, added: false });
        BodyId(self.bodies.len() - 1)
    }

    /// `cpBodyNew(mass, moment)`: a dynamic body, not yet in the space.
    pub fn new_dynamic_body(&mut self, mass: f64, moment: f64) -> BodyId {
        // SAFETY: no preconditions.
        let ptr = unsafe { ffi::cpBodyNew(mass, moment) };
        self.push_body(ptr)
    }

    /// `cpBodyNewKinematic()`: a body moved only by its velocity, not yet in the space.
    pub fn new_kinematic_body(&mut self) -> BodyId {
        // SAFETY: no preconditions.
        let ptr = unsafe { ffi::cpBodyNewKinematic() };
        self.push_body(ptr)
    }

    /// `cpBodyNewStatic()`: a static body, not yet in the space (pymunk's `space.static_body`
    /// is such a body, added at once).
    pub fn new_static_body(&mut self) -> BodyId {
        // SAFETY: no preconditions.
        let ptr = unsafe { ffi::cpBodyNewStatic() };
        self.push_body(ptr)
    }

    fn body(&self, id: BodyId) -> *mut ffi::cpBody {
        self.bodies[id.0].ptr.as_ptr()
    }

    fn shape(&self, id: ShapeId) -> *mut ffi::cpShape {
        self.shapes[id.0].ptr.as_ptr()
    }

    /// `cpSpaceAddBody`. Adding twice is a no-op.
    pub fn add_body(&mut self, id: BodyId) {
        if !self.bodies[id.0].added {
            // SAFETY: the body is alive, owned by self, and not in any space.
            unsafe { ffi::cpSpaceAddBody(self.ptr.as_ptr(), self.body(id)) };
            self.bodies[id.0].added = true;
        }
    }

    /// `cpSpaceAddShape`. The shape's body must have been added (pymunk asserts the same).
    pub fn add_shape(&mut self, id: ShapeId) {
        if !self.shapes[id.0].added {
            // SAFETY: the shape and its body are alive and owned by self; the body is in this
            // space because shapes are only created for bodies of this space and callers add
            // bodies first (checked below in debug builds of pushbench).
            unsafe { ffi::cpSpaceAddShape(self.ptr.as_ptr(), self.shape(id)) };
            self.shapes[id.0].added = true;
        }
    }

    fn push_shape(&mut self, ptr: *mut ffi::cpShape) -> ShapeId {
        let ptr = NonNull::new(ptr).expect("Chipmunk returned a null shape");
        self.shapes.push(ShapeEntry { ptr, added: false });
        ShapeId(self.shapes.len() - 1)
    }

    /// `cpSegmentShapeNew(body, a, b, radius)`, px.
    pub fn new_segment(&mut self, body: BodyId, a: [f64; 2], b: [f64; 2], radius: f64) -> ShapeId {
        // SAFETY: body alive and owned by self.
        let ptr = unsafe { ffi::cpSegmentShapeNew(self.body(body), v(a), v(b), radius) };
        self.push_shape(ptr)
    }

    /// `cpCircleShapeNew(body, radius, offset)`, px.
    pub fn new_circle(&mut self, body: BodyId, radius: f64, offset: [f64; 2]) -> ShapeId {
        // SAFETY: body alive and owned by self.
        let ptr = unsafe { ffi::cpCircleShapeNew(self.body(body), radius, v(offset)) };
        self.push_shape(ptr)
    }

    /// `cpPolyShapeNew(body, verts, identity, radius)`: Chipmunk stores the convex hull of
    /// `verts` (it may reorder them; read them back with [`Space::poly_vertices`]).
    pub fn new_poly(&mut self, body: BodyId, verts: &[[f64; 2]], radius: f64) -> ShapeId {
        let cv: Vec<ffi::cpVect> = verts.iter().map(|&p| v(p)).collect();
        let identity = ffi::cpTransform {
            a: 1.0,
            b: 0.0,
            c: 0.0,
            d: 1.0,
            tx: 0.0,
            ty: 0.0,
        };
        // SAFETY: body alive; `cv` outlives the call and holds `len` vertices.
        let ptr = unsafe {
            ffi::cpPolyShapeNew(
                self.body(body),
                cv.len() as c_int,
                cv.as_ptr(),
                identity,
                radius,
            )
        };
        self.push_shape(ptr)
    }

    /// A poly shape's vertices in body coordinates, in Chipmunk's (hull) order.
    pub fn poly_vertices(&self, shape: ShapeId) -> Vec<[f64; 2]> {
        let s = self.shape(shape);
        // SAFETY: `s` is a poly shape created by `new_poly` (caller contract: only poly ids);
        // indices are within the count Chipmunk reports.
        unsafe {
            let n = ffi::cpPolyShapeGetCount(s);
            (0..n).map(|i| a(ffi::cpPolyShapeGetVert(s, i))).collect()
        }
    }

    /// `cpShapeSetFilter` with group 0 and the given category and mask bits.
    pub fn set_shape_filter(&mut self, shape: ShapeId, categories: u32, mask: u32) {
        let filter = ffi::cpShapeFilter {
            group: 0,
            categories,
            mask,
        };
        // SAFETY: valid shape owned by self.
        unsafe { ffi::cpShapeSetFilter(self.shape(shape), filter) }
    }

    /// `cpShapeSetFriction`: the shape's Coulomb friction coefficient (Chipmunk's contact
    /// uses the product of the two shapes' values; 0 by default, as every gym_pusht shape).
    pub fn set_shape_friction(&mut self, shape: ShapeId, friction: f64) {
        // SAFETY: valid shape owned by self.
        unsafe { ffi::cpShapeSetFriction(self.shape(shape), friction) }
    }

    /// Sets the fill colour that [`Space::debug_draw`] reports for this shape (pymunk's
    /// `shape.color`), RGBA 0–255.
    pub fn set_shape_color(&mut self, shape: ShapeId, rgba: [u8; 4]) {
        let packed = u32::from_le_bytes(rgba) as usize;
        // SAFETY: valid shape; the user data is an integer, never dereferenced.
        unsafe { ffi::cpShapeSetUserData(self.shape(shape), packed as *mut c_void) }
    }

    /// `cpBodySetPosition`: moves the body origin to `p` (px), keeping the angle.
    pub fn set_position(&mut self, body: BodyId, p: [f64; 2]) {
        // SAFETY: valid body owned by self.
        unsafe { ffi::cpBodySetPosition(self.body(body), v(p)) }
    }

    /// `cpBodyGetPosition`: the body origin, px.
    pub fn position(&self, body: BodyId) -> [f64; 2] {
        // SAFETY: valid body owned by self.
        unsafe { a(ffi::cpBodyGetPosition(self.body(body))) }
    }

    /// `cpBodySetAngle`, rad: rotates about the centre of gravity, so the origin moves when the
    /// centre of gravity is not at the origin (gym_pusht's legacy quirk).
    pub fn set_angle(&mut self, body: BodyId, angle: f64) {
        // SAFETY: valid body owned by self.
        unsafe { ffi::cpBodySetAngle(self.body(body), angle) }
    }

    /// `cpBodyGetAngle`, rad (not wrapped).
    pub fn angle(&self, body: BodyId) -> f64 {
        // SAFETY: valid body owned by self.
        unsafe { ffi::cpBodyGetAngle(self.body(body)) }
    }

    /// `cpBodySetVelocity`, px/s.
    pub fn set_velocity(&mut self, body: BodyId, vel: [f64; 2]) {
        // SAFETY: valid body owned by self.
        unsafe { ffi::cpBodySetVelocity(self.body(body), v(vel)) }
    }

    /// `cpBodyGetVelocity`, px/s (of the centre of gravity).
    pub fn velocity(&self, body: BodyId) -> [f64; 2] {
        // SAFETY: valid body owned by self.
        unsafe { a(ffi::cpBodyGetVelocity(self.body(body))) }
    }

    /// `cpBodyGetAngularVelocity`, rad/s.
    pub fn angular_velocity(&self, body: BodyId) -> f64 {
        // SAFETY: valid body owned by self.
        unsafe { ffi::cpBodyGetAngularVelocity(self.body(body)) }
    }

    /// `cpBodySetCenterOfGravity`, body coordinates, px.
    pub fn set_center_of_gravity(&mut self, body: BodyId, cog: [f64; 2]) {
        // SAFETY: valid body owned by self.
        unsafe { ffi::cpBodySetCenterOfGravity(self.body(body), v(cog)) }
    }

    /// `cpBodyLocalToWorld`: a body-frame point in world coordinates, px.
    pub fn local_to_world(&self, body: BodyId, p: [f64; 2]) -> [f64; 2] {
        // SAFETY: valid body owned by self.
        unsafe { a(ffi::cpBodyLocalToWorld(self.body(body), v(p))) }
    }

    /// Installs a collision handler for collision types (a, b) whose post-solve callback adds
    /// each arbiter's contact count to [`Space::contact_points`], like gym_pusht's
    /// `_handle_collision`. Begin/pre-solve keep Chipmunk's defaults (accept every contact).
    pub fn count_contacts(&mut self, type_a: usize, type_b: usize) {
        // SAFETY: the returned handler lives as long as the space; the user data points into
        // `self.contact_points`, a Box that is dropped only after the space is freed.
        unsafe {
            let handler = ffi::cpSpaceAddCollisionHandler(self.ptr.as_ptr(), type_a, type_b);
            (*handler).postSolveFunc = Some(count_post_solve);
            (*handler).userData = &*self.contact_points as *const Cell<u64> as *mut c_void;
        }
    }

    /// Contact points counted since the last [`Space::reset_contact_points`].
    pub fn contact_points(&self) -> u64 {
        self.contact_points.get()
    }

    /// Sets the contact-point counter back to zero (gym_pusht does so at every `step`).
    pub fn reset_contact_points(&mut self) {
        self.contact_points.set(0);
    }

    /// Runs `cpSpaceDebugDraw` with pymunk's default options (shapes, constraints and
    /// collision points; pymunk's default colours) and hands every call to `sink`, in order.
    pub fn debug_draw(&mut self, sink: &mut dyn FnMut(DebugDrawCall)) {
        fn col(c: ffi::cpSpaceDebugColor) -> DebugColor {
            [c.r, c.g, c.b, c.a]
        }
        fn rgba(r: f32, g: f32, b: f32, a: f32) -> ffi::cpSpaceDebugColor {
            ffi::cpSpaceDebugColor { r, g, b, a }
        }
        type Sink<'a> = &'a mut dyn FnMut(DebugDrawCall);
        // SAFETY (all trampolines): `data` is the `&mut Sink` passed below, alive for the
        // duration of cpSpaceDebugDraw; pointers from Chipmunk are valid for the call.
        unsafe extern "C" fn circle(
            p: ffi::cpVect,
            angle: f64,
            radius: f64,
            o: ffi::cpSpaceDebugColor,
            f: ffi::cpSpaceDebugColor,
            data: *mut c_void,
        ) {
            let sink = unsafe { &mut *(data as *mut Sink) };
            sink(DebugDrawCall::Circle {
                center: a(p),
                angle,
                radius,
                outline: col(o),
                fill: col(f),
            });
        }
        unsafe extern "C" fn segment(
            pa: ffi::cpVect,
            pb: ffi::cpVect,
            c: ffi::cpSpaceDebugColor,
            data: *mut c_void,
        ) {
            let sink = unsafe { &mut *(data as *mut Sink) };
            sink(DebugDrawCall::Segment {
                a: a(pa),
                b: a(pb),
                color: col(c),
            });
        }
        unsafe extern "C" fn fat_segment(
            pa: ffi::cpVect,
            pb: ffi::cpVect,
            radius: f64,
            o: ffi::cpSpaceDebugColor,
            f: ffi::cpSpaceDebugColor,
            data: *mut c_void,
        ) {
            let sink = unsafe { &mut *(data as *mut Sink) };
            sink(DebugDrawCall::FatSegment {
                a: a(pa),
                b: a(pb),
                radius,
                outline: col(o),
                fill: col(f),
            });
        }
        unsafe extern "C" fn polygon(
            count: c_int,
            verts: *const ffi::cpVect,
            radius: f64,
            o: ffi::cpSpaceDebugColor,
            f: ffi::cpSpaceDebugColor,
            data: *mut c_void,
        ) {
            let sink = unsafe { &mut *(data as *mut Sink) };
            let verts = unsafe { std::slice::from_raw_parts(verts, count.max(0) as usize) };
            let verts = verts.iter().map(|&p| a(p)).collect();
            sink(DebugDrawCall::Polygon {
                verts,
                radius,
                outline: col(o),
                fill: col(f),
            });
        }
        unsafe extern "C" fn dot(
            size: f64,
            p: ffi::cpVect,
            c: ffi::cpSpaceDebugColor,
            data: *mut c_void,
        ) {
            let sink = unsafe { &mut *(data as *mut Sink) };
            sink(DebugDrawCall::Dot {
                size,
                pos: a(p),
                color: col(c),
            });
        }
        unsafe extern "C" fn color_for_shape(
            shape: *mut ffi::cpShape,
            _data: *mut c_void,
        ) -> ffi::cpSpaceDebugColor {
            let packed = unsafe { ffi::cpShapeGetUserData(shape) } as usize as u32;
            let [r, g, b, al] = packed.to_le_bytes();
            rgba(r as f32, g as f32, b as f32, al as f32)
        }
        let mut sink_ref: Sink = sink;
        let mut options = ffi::cpSpaceDebugDrawOptions {
            drawCircle: circle,
            drawSegment: segment,
            drawFatSegment: fat_segment,
            drawPolygon: polygon,
            drawDot: dot,
            flags: ffi::CP_SPACE_DEBUG_DRAW_SHAPES
                | ffi::CP_SPACE_DEBUG_DRAW_CONSTRAINTS
                | ffi::CP_SPACE_DEBUG_DRAW_COLLISION_POINTS,
            shapeOutlineColor: rgba(44.0, 62.0, 80.0, 255.0),
            colorForShape: color_for_shape,
            constraintColor: rgba(142.0, 68.0, 173.0, 255.0),
            collisionPointColor: rgba(231.0, 76.0, 60.0, 255.0),
            data: &mut sink_ref as *mut Sink as *mut c_void,
        };
        // SAFETY: valid space and options; callbacks only touch `sink_ref`.
        unsafe { ffi::cpSpaceDebugDraw(self.ptr.as_ptr(), &mut options) }
    }
}

impl Default for Space {
    fn default() -> Self {
        Self::new()
    }
}

impl Drop for Space {
    fn drop(&mut self) {
        // SAFETY: every pointer is owned by self and freed exactly once: shapes are removed
        // from the space and freed before their bodies, then the space itself.
        unsafe {
            let space = self.ptr.as_ptr();
            for s in &self.shapes {
                if s.added {
                    ffi::cpSpaceRemoveShape(space, s.ptr.as_ptr());
                }
            }
            for b in &self.bodies {
                if b.added {
                    ffi::cpSpaceRemoveBody(space, b.ptr.as_ptr());
                }
            }
            for s in &self.shapes {
                ffi::cpShapeFree(s.ptr.as_ptr());
            }
            for b in &self.bodies {
                ffi::cpBodyFree(b.ptr.as_ptr());
            }
            ffi::cpSpaceFree(space);
        }
    }
}

/// A free-standing body used only for its transform (gym_pusht's `get_goal_pose_body`):
/// `cpBodyNew(1, moment)`, position then angle, then `local_to_world`.
pub fn pose_local_to_world(position: [f64; 2], angle: f64, points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    // SAFETY: the body is created, used and freed here; it is never added to a space.
    unsafe {
        let body = ffi::cpBodyNew(1.0, 1.0);
        ffi::cpBodySetPosition(body, v(position));
        ffi::cpBodySetAngle(body, angle);
        let out = points
            .iter()
            .map(|&p| a(ffi::cpBodyLocalToWorld(body, v(p))))
            .collect();
        ffi::cpBodyFree(body);
        out
    }
}
