// What both pages (one take, a comparison) share around their panels: elements by id, facts
// and readouts as text (never markup), and the keyboard: the guard that leaves a control its
// own keys, and the player's keys.
// provides: $, fact, signed, bold, readout, frameFrom, ownKey, keyHandler, playerKeys
// uses:

const $ = (id) => document.getElementById(id);

function fact(list, name, value) {
  const item = document.createElement("div"), term = document.createElement("dt"), detail = document.createElement("dd");
  term.textContent = name; detail.textContent = value;
  item.append(term, detail); list.append(item);
}

const signed = (value, digits) => `${value >= 0 ? "+" : "−"}${Math.abs(value).toFixed(digits)}`;

function bold(text) {
  const element = document.createElement("b");
  element.textContent = text;
  return element;
}

function readout(label, value) {
  const fragment = document.createDocumentFragment();
  fragment.append(label, bold(value));
  return fragment;
}

/** The first of `frames` (in time order) after `frame` (direction +1), or the last before it (-1); undefined if none. */
function frameFrom(frames, frame, direction) {
  return direction > 0 ? frames.find((f) => f > frame) : frames.findLast((f) => f < frame);
}

/** Whether `key` on the focused `target` is its own (a button's Space, a menu's arrows). */
function ownKey(target, key) {
  if (target instanceof HTMLSelectElement) return true;
  const pressable = target instanceof HTMLButtonElement || target instanceof HTMLInputElement || target instanceof HTMLElement && target.tagName === "SUMMARY";
  return pressable && (key === " " || key === "Enter");
}

/** A keydown listener running `actionsFor(event)[event.key]`, unless the key is the focused
 * control's own or comes with a modifier (AltGr, which types [ ] on many layouts, passes). */
function keyHandler(actionsFor) {
  return (event) => {
    const altGr = event.ctrlKey && event.altKey;  // how Windows reports AltGr
    if (ownKey(event.target, event.key) || event.metaKey || ((event.ctrlKey || event.altKey) && !altGr)) return;
    const action = actionsFor(event)[event.key];
    if (!action) return;
    event.preventDefault();
    action();
  };
}

/** The player's keys: Space, the arrows (Shift: a second), Home, End, Esc (end the loop), - and +. */
function playerKeys(event, player) {
  const second = Math.max(1, Math.round(player.take.fps));
  return {
    " ": () => player.toggle(),
    ArrowRight: () => player.step(event.shiftKey ? second : 1),
    ArrowLeft: () => player.step(event.shiftKey ? -second : -1),
    Home: () => player.seek(0),
    End: () => player.seek(player.take.frames - 1),
    Escape: () => player.setLoop(null),
    "-": () => player.stepSpeed(-1), "+": () => player.stepSpeed(1), "=": () => player.stepSpeed(1),
  };
}
