// The demos' figure in the browser (anywidget ES module; see _figure.py).
//
// The kernel draws the figure with matplotlib's Agg and sends each frame as runs of
// equal RGBA pixels (a frame is mostly flat colour: ~25 000 runs for 416 000 pixels;
// about a millisecond to encode in the kernel or to decode here, where a PNG costs
// tens). After the first, a frame is a delta: runs of pixels unchanged since the frame
// it names ("base") are skipped. The view keeps the image it shows (`shown`), writes
// the runs into it, puts the rows that changed on an offscreen canvas and draws them
// onto the image canvas. A delta for another frame than the one shown (a view that
// joined late) is not applied: the view asks for the whole image ("resync").
// A transparent canvas on
// top takes the mouse. The kernel answers each mouse message with an "ack" (a bare
// message, or a flag on the last frame it drew); a move while IN_FLIGHT messages wait
// for theirs is held (only the latest position is kept) and sent at the next ack, so a
// slow frame never queues a backlog behind it. A press, a release and a double click
// are sent at once.

const ACK_TIMEOUT_MS = 500; // a lost ack (kernel restarted) must not freeze a drag
// Mouse messages sent and not yet acknowledged, at most, before a move waits: with two,
// the kernel handles the next move while the previous frame travels to the page and
// is drawn.
const IN_FLIGHT = 2;

function render({ model, el }) {
  const [cssWidth, cssHeight] = model.get("_size");
  const ratio = window.devicePixelRatio || 1;
  const div = document.createElement("div");
  div.className = "ls-figure";
  div.style.position = "relative";
  div.style.width = `${cssWidth}px`;
  div.style.height = `${cssHeight}px`;
  const image = document.createElement("canvas");
  image.className = "ls-figure-image";
  const top = document.createElement("canvas");
  top.className = "ls-figure-mouse";
  for (const c of [image, top]) {
    c.width = Math.round(cssWidth * ratio);
    c.height = Math.round(cssHeight * ratio);
    c.style.position = "absolute";
    c.style.left = "0";
    c.style.top = "0";
    c.style.width = `${cssWidth}px`;
    c.style.height = `${cssHeight}px`;
  }
  top.style.cursor = "pointer";
  top.style.touchAction = "none";
  div.append(image, top);
  el.append(div);
  const context = image.getContext("2d");
  const offscreen = document.createElement("canvas");
  const offContext = offscreen.getContext("2d");

  // The image shown: its frame number, size and pixels (one uint32 per RGBA pixel).
  let shown = null;
  let resyncAsked = -Infinity; // performance.now() of the last "resync" sent
  const SKIP = 0x80000000; // a run length with this bit set: keep that many pixels
  const show = (rowFrom, rowTo) => {
    const { width, height } = shown;
    if (offscreen.width !== width || offscreen.height !== height) {
      offscreen.width = width;
      offscreen.height = height;
    }
    if (image.width !== width || image.height !== height) {
      image.width = width;
      image.height = height;
    }
    const rows = rowTo - rowFrom;
    offContext.putImageData(shown.image, 0, 0, 0, rowFrom, width, rows);
    context.drawImage(offscreen, 0, rowFrom, width, rows, 0, rowFrom, width, rows);
  };
  // A canvas the browser dropped (its 2D context lost, e.g. in a background tab) comes
  // back blank: draw the whole image shown again (a delta would redraw only its rows).
  for (const c of [image, offscreen]) {
    c.addEventListener("contextrestored", () => {
      if (shown !== null) show(0, shown.height);
    });
  }
  const u32 = (b) => (b.byteOffset % 4 === 0
    ? new Uint32Array(b.buffer, b.byteOffset, b.byteLength / 4)
    : new Uint32Array(b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength)));
  // A frame is run-length encoded over whole pixels: buffers[0] holds the RGBA of each
  // run that sets pixels, buffers[1] the length of every run (uint32, little-endian;
  // SKIP set: pixels kept). Decoding is synchronous (no stream to wait for), so frames
  // are shown in the order they came.
  const decode = (msg, buffers) => {
    const { width, height, seq, base } = msg;
    const whole = base === null || base === undefined;
    if (!whole && (shown === null || shown.seq !== base || shown.width !== width || shown.height !== height)) {
      const now = performance.now();
      if (now - resyncAsked > ACK_TIMEOUT_MS) {
        resyncAsked = now;
        model.send({ type: "resync" });
      }
      return;
    }
    if (shown === null || shown.width !== width || shown.height !== height) {
      const pixels = new Uint32Array(width * height);
      shown = { seq: 0, width, height, pixels,
        image: new ImageData(new Uint8ClampedArray(pixels.buffer), width, height) };
    }
    const values = u32(buffers[0]);
    const lengths = u32(buffers[1]);
    const out = shown.pixels;
    let at = 0;
    let v = 0;
    let first = -1;
    let last = -1;
    for (let i = 0; i < lengths.length; i++) {
      const n = lengths[i];
      if (n >= SKIP) {
        at += n - SKIP;
        continue;
      }
      if (first < 0) first = at;
      const value = values[v++];
      if (n < 16) {
        for (let k = at; k < at + n; k++) out[k] = value;
      } else {
        out.fill(value, at, at + n);
      }
      at += n;
      last = at;
    }
    if (at !== out.length || v !== values.length) {
      console.error(`lecture_splines figure: a frame of ${at} pixels for ${width}x${height}`);
      shown = null; // its pixels are undefined now: the next delta asks for the whole image
      return;
    }
    shown.seq = seq;
    resyncAsked = -Infinity;
    if (whole) show(0, height);
    else if (first >= 0) show(Math.floor(first / width), Math.floor((last - 1) / width) + 1);
  };
  const onMessage = (msg, buffers) => {
    if (msg.type === "frame") {
      decode(msg, buffers);
      if (msg.ack) acknowledged();
    } else if (msg.type === "ack") {
      acknowledged();
    }
  };
  // The kernel has handled the last mouse message (a bare "ack", or its frame flagged
  // "ack"): send the move kept meanwhile, if any.
  const acknowledged = () => {
    inFlight.shift();
    if (pending) {
      const next = pending;
      pending = null;
      send(next);
    }
  };
  model.on("msg:custom", onMessage);

  let inFlight = []; // performance.now() of each message sent and not acknowledged yet
  let pending = null; // the latest move not sent yet
  let down = false;
  const send = (event) => {
    inFlight.push(performance.now());
    model.send({ type: "mouse", ...event });
  };
  const position = (ev) => {
    const box = top.getBoundingClientRect();
    return {
      x: (ev.clientX - box.left) * (cssWidth / box.width),
      y: (ev.clientY - box.top) * (cssHeight / box.height),
    };
  };
  const button = (ev) => (ev.button === 1 ? 2 : ev.button === 2 ? 3 : 1);

  const onDown = (ev) => {
    // (no preventDefault: the page still gets its mousedown / mouseup)
    down = true;
    top.setPointerCapture(ev.pointerId);
    pending = null;
    send({ name: "press", ...position(ev), button: button(ev), dblclick: false });
  };
  const onMove = (ev) => {
    if (!down) return;
    const event = { name: "move", ...position(ev), button: 1, dblclick: false };
    const now = performance.now();
    inFlight = inFlight.filter((t) => now - t < ACK_TIMEOUT_MS); // lost acks expire
    if (inFlight.length >= IN_FLIGHT) {
      pending = event;
    } else {
      send(event);
    }
  };
  const onUp = (ev) => {
    if (!down) return;
    down = false;
    pending = null;
    send({ name: "release", ...position(ev), button: button(ev), dblclick: false });
  };
  const onDouble = (ev) => {
    ev.preventDefault();
    send({ name: "press", ...position(ev), button: 1, dblclick: true });
    send({ name: "release", ...position(ev), button: 1, dblclick: false });
  };
  const onMenu = (ev) => ev.preventDefault(); // right click removes a point
  // The page must not see the mouse over the figure: on a mousedown JupyterLab starts
  // tracking a drag of cells, and its listeners then cost milliseconds per move.
  const keep = (ev) => ev.stopPropagation();
  for (const type of ["pointerdown", "pointermove", "pointerup", "pointercancel", "mousedown", "mousemove",
    "mouseup", "click", "dblclick"]) top.addEventListener(type, keep);
  top.addEventListener("pointerdown", onDown);
  top.addEventListener("pointermove", onMove);
  top.addEventListener("pointerup", onUp);
  top.addEventListener("pointercancel", onUp);
  top.addEventListener("dblclick", onDouble);
  top.addEventListener("contextmenu", onMenu);

  model.send({ type: "ready", ratio });
  return () => {
    model.off("msg:custom", onMessage);
  };
}

export default { render };
