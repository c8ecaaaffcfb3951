// The current frame and playback: play and pause, speed (0.25x to 2x) and a loop between two
// frames. Every change calls `render()` at once, so a seek is drawn before it returns.
// provides: SPEEDS, Player
// uses:

const SPEEDS = [0.25, 0.5, 1, 1.5, 2];

class Player {
  constructor(take, render) {
    this.take = take; this.render = render;
    this.frame = 0; this.playing = false; this.speed = 1; this.loop = null;
    this.clock = null;  // {time, frame}: where playback started, in performance.now() ms
    this.pending = 0;  // the requested animation frame, cancelled by pause
    this.tick = this.tick.bind(this);
  }

  seek(frame) {
    const n = Math.round(Number(frame));
    if (!Number.isFinite(n)) throw new TypeError(`seek(${frame}): expected a frame number`);
    this.frame = Math.max(0, Math.min(this.take.frames - 1, n));
    if (this.playing) this.clock = { time: performance.now(), frame: this.frame };
    this.render();
  }

  step(frames) { this.seek(this.frame + frames); }

  play() {
    if (this.playing) return;
    const [start, end] = this.loop || [0, this.take.frames - 1];
    if (this.frame >= end || this.frame < start) this.frame = start;
    this.playing = true;
    this.clock = { time: performance.now(), frame: this.frame };
    this.render();
    this.pending = requestAnimationFrame(this.tick);
  }

  pause() {
    if (!this.playing) return;
    this.playing = false;
    cancelAnimationFrame(this.pending);
    this.render();
  }

  toggle() { if (this.playing) this.pause(); else this.play(); }

  setSpeed(speed) {
    const value = Number(speed);
    if (!SPEEDS.includes(value)) throw new RangeError(`speed ${speed}: expected one of ${SPEEDS.join(", ")}`);
    this.speed = value;
    if (this.playing) this.clock = { time: performance.now(), frame: this.frame };
    this.render();
  }

  /** The next speed of SPEEDS up (direction +1) or down (-1), if there is one. */
  stepSpeed(direction) {
    const next = SPEEDS[SPEEDS.indexOf(this.speed) + direction];
    if (next !== undefined) this.setSpeed(next);
  }

  /** Loop frames start..end (inclusive), or null for none. */
  setLoop(span) {
    if (span === null) { this.loop = null; this.render(); return; }
    const [a, b] = span.map((f) => Math.max(0, Math.min(this.take.frames - 1, Math.round(Number(f)))));
    if (!(b > a)) throw new RangeError(`loop [${span}]: expected two frames, the first before the second`);
    this.loop = [a, b];
    if (this.frame < a || this.frame > b) this.frame = a;
    if (this.playing) this.clock = { time: performance.now(), frame: this.frame };
    this.render();
  }

  tick(now) {
    if (!this.playing) return;
    const [start, end] = this.loop || [0, this.take.frames - 1];
    const elapsed = Math.max(0, now - this.clock.time) / 1000;  // rAF's time may precede the clock's
    // A frame's time reached exactly (1/60 s ticks at 30 fps) must not fall short by rounding.
    let frame = this.clock.frame + Math.floor(elapsed * this.take.fps * this.speed + 1e-6);
    if (frame > end) {
      if (this.loop) {
        frame = start + ((frame - start) % (end - start + 1));  // keep the overshoot: no stutter
      } else {
        this.frame = end;
        this.playing = false;
        this.render();
        return;
      }
    }
    if (frame !== this.frame) { this.frame = frame; this.render(); }
    this.pending = requestAnimationFrame(this.tick);
  }
}
