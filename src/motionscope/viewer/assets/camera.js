// An orbit camera about a target point (Z up), with perspective or orthographic projection,
// and the mouse and touch gestures that move it.
// provides: OrbitCamera, attachOrbitControls
// uses:

class OrbitCamera {
  constructor({ azimuth = -2.2, elevation = 0.25, distance = 4, fov = 0.8 } = {}) {
    this.home = { azimuth, elevation, distance };
    this.fov = fov;
    this.pan = [0, 0, 0];  // metres added to the target the figure sets
    this.reset();
  }

  reset() {
    Object.assign(this, this.home);
    this.pan = [0, 0, 0];
  }

  /** Unit vectors: right, up and forward (from the eye to the target) on screen. */
  basis() {
    const ce = Math.cos(this.elevation), se = Math.sin(this.elevation);
    const ca = Math.cos(this.azimuth), sa = Math.sin(this.azimuth);
    const forward = [-ce * ca, -ce * sa, -se];
    const right = [-sa, ca, 0];  // forward x Z, normalized
    const up = [right[1] * forward[2] - right[2] * forward[1], right[2] * forward[0] - right[0] * forward[2],
      right[0] * forward[1] - right[1] * forward[0]];
    return { right, up, forward };
  }

  /** A projector of world points to CSS pixels for a canvas of width x height looking at
   * `target` ([x, y, z] m, before panning). project(p) -> [x, y, depth] or null behind;
   * project.focal: pixels per metre at a depth of 1 m. */
  projector(width, height, target) {
    const { right, up, forward } = this.basis();
    const t = [target[0] + this.pan[0], target[1] + this.pan[1], target[2] + this.pan[2]];
    const eye = [t[0] - forward[0] * this.distance, t[1] - forward[1] * this.distance, t[2] - forward[2] * this.distance];
    const focal = 0.5 * height / Math.tan(this.fov / 2), cx = width / 2, cy = height / 2;
    const project = (p) => {
      const d = [p[0] - eye[0], p[1] - eye[1], p[2] - eye[2]];
      const z = d[0] * forward[0] + d[1] * forward[1] + d[2] * forward[2];
      if (z < 0.05) return null;
      const x = d[0] * right[0] + d[1] * right[1] + d[2] * right[2];
      const y = d[0] * up[0] + d[1] * up[1] + d[2] * up[2];
      return [cx + focal * x / z, cy - focal * y / z, z];
    };
    project.focal = focal;  // pixels per metre at unit depth
    return project;
  }

  orbit(dx, dy) {
    this.azimuth -= dx * 0.008;
    this.elevation = Math.max(-1.45, Math.min(1.45, this.elevation + dy * 0.008));
  }

  zoom(factor) {
    this.distance = Math.max(0.5, Math.min(60, this.distance * factor));
  }

  /** Move the target by dx, dy CSS pixels of a canvas `height` tall. */
  shift(dx, dy, height) {
    const { right, up } = this.basis();
    const metres = (2 * this.distance * Math.tan(this.fov / 2)) / height;
    for (let i = 0; i < 3; i++) this.pan[i] += (-dx * right[i] + dy * up[i]) * metres;
  }
}

/** Mouse and touch on `element` move `camera`; `orbitOnly` leaves out zoom and pan.
 * `changed()` is called after every move. */
function attachOrbitControls(element, camera, changed, { orbitOnly = false } = {}) {
  const pointers = new Map();
  let last = null;  // {x, y, spread} of the gesture at the previous event
  const gesture = () => {
    const points = [...pointers.values()];
    const x = points.reduce((s, p) => s + p.x, 0) / points.length;
    const y = points.reduce((s, p) => s + p.y, 0) / points.length;
    const spread = points.length > 1 ? Math.hypot(points[0].x - points[1].x, points[0].y - points[1].y) : 0;
    return { x, y, spread, count: points.length };
  };
  element.addEventListener("pointerdown", (event) => {
    element.setPointerCapture(event.pointerId);
    pointers.set(event.pointerId, { x: event.clientX, y: event.clientY, button: event.button, shift: event.shiftKey });
    last = gesture();
  });
  element.addEventListener("pointermove", (event) => {
    const pointer = pointers.get(event.pointerId);
    if (!pointer) return;
    pointer.x = event.clientX; pointer.y = event.clientY;
    const now = gesture();
    if (last && now.count === last.count) {
      const dx = now.x - last.x, dy = now.y - last.y;
      if (now.count >= 2 && !orbitOnly) {
        if (last.spread > 0 && now.spread > 0) camera.zoom(last.spread / now.spread);
        camera.shift(dx, dy, element.clientHeight);
      } else if (!orbitOnly && (pointer.button === 2 || pointer.button === 1 || pointer.shift)) {
        camera.shift(dx, dy, element.clientHeight);
      } else {
        camera.orbit(dx, dy);
      }
      changed();
    }
    last = now;
  });
  const end = (event) => { pointers.delete(event.pointerId); last = pointers.size ? gesture() : null; };
  element.addEventListener("pointerup", end);
  element.addEventListener("pointercancel", end);
  element.addEventListener("contextmenu", (event) => event.preventDefault());
  element.addEventListener("dblclick", () => { camera.reset(); changed(); });
  if (!orbitOnly) {
    element.addEventListener("wheel", (event) => {
      event.preventDefault();
      camera.zoom(Math.exp(event.deltaY * 0.0012));
      changed();
    }, { passive: false });
  }
}
