// review_app's page bridge: what viser's widgets cannot send or do, between this page and the server.
//
// Loaded once per page by review_app/viewer/bridge.py. It talks to the server through one hidden
// viser text input (label "review_app bridge"): each batch of events is written there as JSON
// {"seq": n, "events": [...]}, which viser sends as an ordinary GUI update. The server talks back
// through the data-state attribute (JSON) of the hidden #review-app-state element, which it rewrites.
// Everything from the server is shown with textContent, never as HTML.
(function () {
  "use strict";
  const BRIDGE_LABEL = "review_app bridge";
  const FLUSH_MS = 80; // viser throttles GUI updates to 50 ms: one batch per flush, none lost.
  let seq = 0;
  let queue = [];
  let state = {};
  let lastStateText = "";
  let lastSpeechText = "";
  let speechState = null;
  const handled = {}; // one-shot actions done: name -> seq
  const attached = new WeakSet();
  let lastPointer = { x: 0, y: 0 };

  function stateElement() {
    return document.getElementById("review-app-state");
  }

  function bridgeInput() {
    for (const label of document.querySelectorAll("label")) {
      if (label.textContent === BRIDGE_LABEL) {
        const row = label.closest(".mantine-Flex-root") || label.parentElement.parentElement.parentElement;
        const input = row && row.querySelector("input");
        if (input) {
          const box = row.parentElement;
          if (box && box.style.display !== "none") box.style.display = "none";
          // The bridge's own floating panel (nothing in it but the bridge): out of sight.
          const win = label.closest(".mantine-Paper-root");
          if (win && win.style.display !== "none" && win.textContent.split(BRIDGE_LABEL).join("").trim() === "") {
            win.style.display = "none";
          }
          return input;
        }
      }
    }
    return null;
  }

  function send(event) {
    queue.push(event);
  }

  function flush() {
    if (queue.length === 0) return;
    const input = bridgeInput();
    if (!input) return; // not drawn yet: keep the queue
    seq += 1;
    const text = JSON.stringify({ seq: seq, events: queue });
    queue = [];
    const setter = Object.getOwnPropertyDescriptor(HTMLInputElement.prototype, "value").set;
    setter.call(input, text);
    input.dispatchEvent(new Event("input", { bubbles: true }));
  }

  function editable(target) {
    if (!target || !target.tagName) return false;
    const tag = target.tagName.toLowerCase();
    return tag === "input" || tag === "textarea" || tag === "select" || target.isContentEditable;
  }

  // ---------------------------------------------------------------- keyboard
  window.addEventListener(
    "keydown",
    function (e) {
      if (editable(e.target) || e.ctrlKey || e.metaKey || e.altKey) return;
      readState();
      const keys = state.keys || [];
      if (keys.indexOf(e.key) < 0) return;
      e.preventDefault();
      e.stopPropagation();
      send({ type: "key", key: e.key, shift: e.shiftKey });
    },
    true,
  );

  // ------------------------------------------------------------------- plots
  function plotTitle(root) {
    const title = root.querySelector(".u-title");
    return title ? title.textContent : null;
  }

  function timeAt(spec, over, clientX) {
    const rect = over.getBoundingClientRect();
    const f = Math.min(Math.max((clientX - rect.left) / Math.max(rect.width, 1), 0), 1);
    return spec.x0 + f * (spec.x1 - spec.x0);
  }

  function rowAt(over, clientY) {
    const rect = over.getBoundingClientRect();
    return Math.min(Math.max((clientY - rect.top) / Math.max(rect.height, 1), 0), 1);
  }

  function widthOf(over) {
    return over.getBoundingClientRect().width; // CSS px: what the server's "a few pixels" are
  }

  function attachPlot(name, over) {
    if (attached.has(over)) return;
    attached.add(over);
    let down = null;
    let hoverSent = 0;
    const spec = () => (state.plots || {})[name];
    over.addEventListener("mousedown", function (e) {
      if (e.button !== 0 || !spec()) return;
      down = { x: e.clientX, t: timeAt(spec(), over, e.clientX) };
    });
    window.addEventListener("mouseup", function (e) {
      if (!down || !spec()) return;
      const t = timeAt(spec(), over, e.clientX);
      if (Math.abs(e.clientX - down.x) < 4) {
        send({ type: "click", plot: name, t: t, row: rowAt(over, e.clientY), width: widthOf(over) });
      } else {
        send({ type: "drag", plot: name, t0: Math.min(down.t, t), t1: Math.max(down.t, t), width: widthOf(over) });
      }
      down = null;
    });
    over.addEventListener(
      "wheel",
      function (e) {
        if (!spec()) return;
        e.preventDefault();
        send({ type: "wheel", plot: name, t: timeAt(spec(), over, e.clientX), dy: e.deltaY, width: widthOf(over) });
      },
      { passive: false },
    );
    over.addEventListener("mousemove", function (e) {
      lastPointer = { x: e.clientX, y: e.clientY };
      const now = Date.now();
      if (!spec() || now - hoverSent < 120) return;
      hoverSent = now;
      send({
        type: "hover",
        plot: name,
        t: timeAt(spec(), over, e.clientX),
        row: rowAt(over, e.clientY),
        width: widthOf(over),
      });
    });
    over.addEventListener("mouseleave", function () {
      send({ type: "hover", plot: name, t: null, row: null });
    });
  }

  function findPlots() {
    const plots = state.plots || {};
    for (const root of document.querySelectorAll(".uplot")) {
      const title = plotTitle(root);
      for (const name of Object.keys(plots)) {
        if (plots[name].title === title) {
          const over = root.querySelector(".u-over");
          if (over) attachPlot(name, over);
        }
      }
    }
  }

  // ----------------------------------------------------------------- tooltip
  let tip = null;
  function showTooltip(text) {
    if (!tip) {
      tip = document.createElement("div");
      tip.id = "review-app-tooltip";
      tip.style.cssText =
        "position:fixed;z-index:1000;max-width:28em;padding:4px 8px;border-radius:4px;" +
        "background:rgba(20,20,20,0.92);color:#fff;font:12px sans-serif;pointer-events:none;white-space:pre-wrap";
      document.body.appendChild(tip);
    }
    if (!text) {
      tip.style.display = "none";
      return;
    }
    tip.textContent = text;
    tip.style.display = "block";
    tip.style.left = Math.min(lastPointer.x + 12, window.innerWidth - 300) + "px";
    tip.style.top = Math.max(lastPointer.y - 40, 0) + "px";
  }

  // ------------------------------------------------------------------ overlay
  let overlay = null;
  function showOverlay(lines) {
    if (!overlay) {
      overlay = document.createElement("div");
      overlay.id = "review-app-overlay";
      overlay.style.cssText =
        "position:fixed;z-index:1001;left:50%;top:20%;transform:translateX(-50%);padding:16px 24px;" +
        "border-radius:8px;background:rgba(20,20,20,0.95);color:#fff;font:14px sans-serif;white-space:pre";
      document.body.appendChild(overlay);
    }
    if (!lines || lines.length === 0) {
      overlay.style.display = "none";
      return;
    }
    overlay.textContent = lines.join("\n");
    overlay.style.display = "block";
  }

  // ------------------------------------------------------------------ speech
  // One <audio> plays the queued sentences one after another, whole; a "spoken" event goes
  // back as each ends. The player box shows the sentence read, stop and replay-the-last.
  let player = null;
  let playing = null; // the item being read, or {replay: true} while the last one is replayed
  let lastRead = null;
  let stopSeq = null;
  const read = new Set(); // ids read (or given up)

  function speechPlayer() {
    if (player) return player;
    const box = document.createElement("div");
    box.id = "review-app-speech";
    box.setAttribute("role", "region");
    box.setAttribute("aria-label", "speech player");
    box.style.cssText =
      "position:fixed;z-index:999;left:356px;bottom:12px;max-width:30em;padding:6px 10px;border-radius:6px;" +
      "background:rgba(20,20,20,0.9);color:#fff;font:12px sans-serif;display:none";
    const line = document.createElement("div");
    line.id = "review-app-speech-text";
    const note = document.createElement("div");
    note.id = "review-app-speech-note";
    note.style.cssText = "opacity:0.8";
    const audio = document.createElement("audio");
    audio.id = "review-app-speech-audio";
    audio.controls = true;
    audio.style.cssText = "height:28px;width:100%;margin-top:4px";
    const buttons = document.createElement("div");
    const stop = document.createElement("button");
    stop.textContent = "■ stop";
    stop.addEventListener("click", function () {
      stopReading();
      send({ type: "speech", action: "stop" });
    });
    const replay = document.createElement("button");
    replay.textContent = "↻ replay last sentence";
    replay.addEventListener("click", function () {
      if (!lastRead || playing) return;
      playing = { replay: true };
      start(lastRead);
    });
    for (const b of [stop, replay]) {
      b.style.cssText = "margin:4px 6px 0 0;font:12px sans-serif;cursor:pointer";
      buttons.appendChild(b);
    }
    audio.addEventListener("ended", function () {
      finished(true);
    });
    audio.addEventListener("error", function () {
      if (playing) finished(false);
    });
    box.append(line, audio, note, buttons);
    document.body.appendChild(box);
    player = { box: box, line: line, note: note, audio: audio };
    return player;
  }

  function start(item) {
    const p = speechPlayer();
    p.audio.src = item.src;
    p.audio.dataset.text = item.text;
    p.audio.dataset.id = String(item.id);
    p.line.textContent = "🔊 " + item.text;
    const promise = p.audio.play();
    if (promise) {
      promise.catch(function (err) {
        if (err && err.name === "AbortError") return; // replaced by the next sentence or stopped
        p.note.textContent = "the browser did not play the sound (" + (err && err.name) + "): press play";
        finished(false);
      });
    }
  }

  function finished(ok) {
    const item = playing;
    playing = null;
    if (item && !item.replay) {
      read.add(item.id);
      lastRead = item;
      send({ type: "spoken", id: item.id, ok: ok });
    }
    readNext();
  }

  function stopReading() {
    const p = speechPlayer();
    for (const item of (state.speech && state.speech.items) || []) read.add(item.id);
    if (playing && !playing.replay) lastRead = playing;
    playing = null;
    p.audio.pause();
    p.line.textContent = "stopped";
  }

  function readNext() {
    const s = state.speech;
    if (!s) return;
    const p = speechPlayer();
    p.box.style.display = "block";
    if (stopSeq !== null && s.stop !== stopSeq) stopReading();
    stopSeq = s.stop;
    if (!playing) {
      const next = (s.items || []).find(function (item) {
        return !read.has(item.id);
      });
      if (next) {
        playing = next;
        start(next);
      }
    }
    const behind = Math.max((s.reading || []).length - (playing ? 1 : 0), 0);
    p.note.textContent =
      (s.waiting ? "playback waits for the reader" : "") +
      (behind ? (s.waiting ? " · " : "") + behind + " more to read" : "");
  }

  // ------------------------------------------------------------ server state
  function once(name, action) {
    const a = state[name];
    if (!a || handled[name] === a.seq) return;
    handled[name] = a.seq;
    action(a);
  }

  function applyState() {
    if (typeof state.url === "string" && state.url !== location.pathname + location.search + location.hash) {
      history.replaceState(null, "", state.url);
    }
    showTooltip(state.tooltip || "");
    showOverlay(state.overlay || null);
    once("copy", function (a) {
      const done = () => send({ type: "copied", seq: a.seq });
      if (navigator.clipboard && window.isSecureContext) {
        navigator.clipboard.writeText(a.text).then(done, done);
      } else {
        const area = document.createElement("textarea");
        area.value = a.text;
        document.body.appendChild(area);
        area.select();
        try {
          document.execCommand("copy");
        } catch (err) {}
        area.remove();
        done();
      }
    });
    once("scroll", function (a) {
      const el = document.getElementById(a.id);
      if (el) el.scrollIntoView({ block: "nearest" });
    });
  }

  // ---------------------------------------------------------------- viewport
  // The 3D view's width (CSS px) and each sent plot's drawing width, whenever either changes
  // by a few px (a window resize, a dock dragged): the server sizes the timeline strip to it.
  let lastViewport = "";
  function sendViewport() {
    let view = null;
    for (const c of document.querySelectorAll("canvas")) {
      if (c.closest(".uplot")) continue;
      const r = c.getBoundingClientRect();
      if (!view || r.width * r.height > view.width * view.height) view = r;
    }
    if (!view || view.width < 1) return;
    const plots = {};
    for (const root of document.querySelectorAll(".uplot")) {
      const title = plotTitle(root);
      const over = root.querySelector(".u-over");
      for (const name of Object.keys(state.plots || {})) {
        if (over && state.plots[name].title === title) plots[name] = Math.round(over.getBoundingClientRect().width);
      }
    }
    const key = JSON.stringify([Math.round(view.width / 4), Math.round(view.height / 4), plots]);
    if (key === lastViewport) return;
    lastViewport = key;
    send({ type: "viewport", width: view.width, height: view.height, plots: plots });
  }

  // The server's state, read again when the attribute has changed (each poll, and before a key
  // is judged, so a key pressed just after the page learnt its shortcuts is not lost).
  function readState() {
    const el = stateElement();
    if (!el) return;
    const text = el.getAttribute("data-state") || "{}";
    if (text === lastStateText) return;
    lastStateText = text;
    try {
      state = JSON.parse(text);
    } catch (err) {
      state = {};
    }
    state.speech = speechState;
    applyState();
  }

  function poll() {
    const speechEl = document.getElementById("review-app-state-speech");
    if (speechEl) {
      const text = speechEl.getAttribute("data-state") || "{}";
      if (text !== lastSpeechText) {
        lastSpeechText = text;
        try {
          speechState = JSON.parse(text).speech || null;
        } catch (err) {
          speechState = null;
        }
        state.speech = speechState;
        readNext();
      }
    }
    readState();
    findPlots();
    sendViewport();
    flush();
  }

  send({ type: "url", origin: location.origin, path: location.pathname, search: location.search, hash: location.hash });
  window.setInterval(poll, FLUSH_MS);
})();
