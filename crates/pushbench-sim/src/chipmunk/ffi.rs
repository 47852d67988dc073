//! Raw declarations of the Chipmunk 7.0.3 C API that pushbench uses (built from Debian's source
//! package by build.rs, `cpFloat = double`). Layouts follow `include/chipmunk/*.h`.

#![allow(non_camel_case_types, non_snake_case, dead_code)]

use std::os::raw::{c_int, c_uint, c_void};

/// `cpVect`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct cpVect {
    pub x: f64,
    pub y: f64,
}

/// `cpTransform` (2×3 affine matrix, column-major with translation last).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct cpTransform {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub d: f64,
    pub tx: f64,
    pub ty: f64,
}

/// `cpShapeFilter`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct cpShapeFilter {
    pub group: usize,
    pub categories: c_uint,
    pub mask: c_uint,
}

/// Opaque `cpSpace`.
#[repr(C)]
pub struct cpSpace {
    _private: [u8; 0],
}
/// Opaque `cpBody`.
#[repr(C)]
pub struct cpBody {
    _private: [u8; 0],
}
/// Opaque `cpShape`.
#[repr(C)]
pub struct cpShape {
    _private: [u8; 0],
}
/// Opaque `cpArbiter`.
#[repr(C)]
pub struct cpArbiter {
    _private: [u8; 0],
}

pub type cpBool = u8;
pub type cpCollisionBeginFunc =
    Option<unsafe extern "C" fn(*mut cpArbiter, *mut cpSpace, *mut c_void) -> cpBool>;
pub type cpCollisionPreSolveFunc = cpCollisionBeginFunc;
pub type cpCollisionPostSolveFunc =
    Option<unsafe extern "C" fn(*mut cpArbiter, *mut cpSpace, *mut c_void)>;
pub type cpCollisionSeparateFunc = cpCollisionPostSolveFunc;

/// `cpCollisionHandler`.
#[repr(C)]
pub struct cpCollisionHandler {
    pub typeA: usize,
    pub typeB: usize,
    pub beginFunc: cpCollisionBeginFunc,
    pub preSolveFunc: cpCollisionPreSolveFunc,
    pub postSolveFunc: cpCollisionPostSolveFunc,
    pub separateFunc: cpCollisionSeparateFunc,
    pub userData: *mut c_void,
}

/// `cpSpaceDebugColor`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct cpSpaceDebugColor {
    pub r: f32,
    pub g: f32,
    pub b: f32,
    pub a: f32,
}

pub type DrawCircle =
    unsafe extern "C" fn(cpVect, f64, f64, cpSpaceDebugColor, cpSpaceDebugColor, *mut c_void);
pub type DrawSegment = unsafe extern "C" fn(cpVect, cpVect, cpSpaceDebugColor, *mut c_void);
pub type DrawFatSegment =
    unsafe extern "C" fn(cpVect, cpVect, f64, cpSpaceDebugColor, cpSpaceDebugColor, *mut c_void);
pub type DrawPolygon = unsafe extern "C" fn(
    c_int,
    *const cpVect,
    f64,
    cpSpaceDebugColor,
    cpSpaceDebugColor,
    *mut c_void,
);
pub type DrawDot = unsafe extern "C" fn(f64, cpVect, cpSpaceDebugColor, *mut c_void);
pub type ColorForShape = unsafe extern "C" fn(*mut cpShape, *mut c_void) -> cpSpaceDebugColor;

pub const CP_SPACE_DEBUG_DRAW_SHAPES: c_int = 1;
pub const CP_SPACE_DEBUG_DRAW_CONSTRAINTS: c_int = 2;
pub const CP_SPACE_DEBUG_DRAW_COLLISION_POINTS: c_int = 4;

/// `cpSpaceDebugDrawOptions`.
#[repr(C)]
pub struct cpSpaceDebugDrawOptions {
    pub drawCircle: DrawCircle,
    pub drawSegment: DrawSegment,
    pub drawFatSegment: DrawFatSegment,
    pub drawPolygon: DrawPolygon,
    pub drawDot: DrawDot,
    pub flags: c_int,
    pub shapeOutlineColor: cpSpaceDebugColor,
    pub colorForShape: ColorForShape,
    pub constraintColor: cpSpaceDebugColor,
    pub collisionPointColor: cpSpaceDebugColor,
    pub data: *mut c_void,
}

unsafe extern "C" {
    pub fn cpSpaceNew() -> *mut cpSpace;
    pub fn cpSpaceFree(space: *mut cpSpace);
    pub fn cpSpaceSetGravity(space: *mut cpSpace, gravity: cpVect);
    pub fn cpSpaceSetDamping(space: *mut cpSpace, damping: f64);
    pub fn cpSpaceStep(space: *mut cpSpace, dt: f64);
    pub fn cpSpaceAddBody(space: *mut cpSpace, body: *mut cpBody) -> *mut cpBody;
    pub fn cpSpaceAddShape(space: *mut cpSpace, shape: *mut cpShape) -> *mut cpShape;
    pub fn cpSpaceRemoveBody(space: *mut cpSpace, body: *mut cpBody);
    pub fn cpSpaceRemoveShape(space: *mut cpSpace, shape: *mut cpShape);
    pub fn cpSpaceAddCollisionHandler(
        space: *mut cpSpace,
        a: usize,
        b: usize,
    ) -> *mut cpCollisionHandler;
    pub fn cpSpaceDebugDraw(space: *mut cpSpace, options: *mut cpSpaceDebugDrawOptions);

    pub fn cpBodyNew(mass: f64, moment: f64) -> *mut cpBody;
    pub fn cpBodyNewKinematic() -> *mut cpBody;
    pub fn cpBodyNewStatic() -> *mut cpBody;
    pub fn cpBodyFree(body: *mut cpBody);
    pub fn cpBodySetPosition(body: *mut cpBody, pos: cpVect);
    pub fn cpBodyGetPosition(body: *const cpBody) -> cpVect;
    pub fn cpBodySetVelocity(body: *mut cpBody, v: cpVect);
    pub fn cpBodyGetVelocity(body: *const cpBody) -> cpVect;
    pub fn cpBodySetAngle(body: *mut cpBody, a: f64);
    pub fn cpBodyGetAngle(body: *const cpBody) -> f64;
    pub fn cpBodyGetAngularVelocity(body: *const cpBody) -> f64;
    pub fn cpBodySetCenterOfGravity(body: *mut cpBody, cog: cpVect);
    pub fn cpBodyLocalToWorld(body: *const cpBody, point: cpVect) -> cpVect;

    pub fn cpSegmentShapeNew(body: *mut cpBody, a: cpVect, b: cpVect, radius: f64) -> *mut cpShape;
    pub fn cpCircleShapeNew(body: *mut cpBody, radius: f64, offset: cpVect) -> *mut cpShape;
    pub fn cpPolyShapeNew(
        body: *mut cpBody,
        count: c_int,
        verts: *const cpVect,
        transform: cpTransform,
        radius: f64,
    ) -> *mut cpShape;
    pub fn cpPolyShapeGetCount(shape: *const cpShape) -> c_int;
    pub fn cpPolyShapeGetVert(shape: *const cpShape, index: c_int) -> cpVect;
    pub fn cpShapeFree(shape: *mut cpShape);
    pub fn cpShapeSetFilter(shape: *mut cpShape, filter: cpShapeFilter);
    pub fn cpShapeSetFriction(shape: *mut cpShape, friction: f64);
    pub fn cpShapeSetUserData(shape: *mut cpShape, data: *mut c_void);
    pub fn cpShapeGetUserData(shape: *const cpShape) -> *mut c_void;

    pub fn cpArbiterGetCount(arb: *const cpArbiter) -> c_int;
}
