// The demos' figure in the browser (anywidget ES module; see _figure.py).
//
// The kernel draws the figure with matplotlib's Agg and sends each frame as runs of
// equal RGBA pixels (a frame is mostly flat colour: ~25 000 runs for 416 000 pixels;
// under a millisecond to encode in the kernel or to decode here, where a PNG costs
// tens): a frame is decoded, put on an offscreen canvas and drawn onto the image
// canvas. A transparent canvas on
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

  const show = (pixels, width, height) => {
    if (offscreen.width !== width || offscreen.height !== height) {
      offscreen.width = width;
      offscreen.height = height;
    }
    if (image.width !== width || image.height !== height) {
      image.width = width;
      image.height = height;
    }
    offContext.putImageData(new ImageData(pixels, width, height), 0, 0);
    context.drawImage(offscreen, 0, 0);
  };
  // A frame is run-length encoded over whole pixels: buffers[0] holds the RGBA of each
  // run, buffers[1] its length (uint32, little-endian). Decoding is synchronous (no
  // stream to wait for), so frames are shown in the order they came.
  const onMessage = (msg, buffers) => {
    if (msg.type === "frame") {
      const { width, height } = msg;
      const values = new Uint32Array(buffers[0].buffer.slice(buffers[0].byteOffset, buffers[0].byteOffset + buffers[0].byteLength));
      const lengths = new Uint32Array(buffers[1].buffer.slice(buffers[1].byteOffset, buffers[1].byteOffset + buffers[1].byteLength));
      const out = new Uint32Array(width * height);
      let at = 0;
      for (let i = 0; i < values.length; i++) {
        const n = lengths[i];
        if (n === 1) out[at] = values[i];
        else out.fill(values[i], at, at + n);
        at += n;
      }
      if (at !== out.length) {
        console.error(`lecture_splines figure: a frame of ${at} pixels for ${width}x${height}`);
        return;
      }
      show(new Uint8ClampedArray(out.buffer), width, height);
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
