// What this page shows of the lab's live panels, told to the server (app/lab/seen.py).
//
// Sent by the server as a viser RunJavascriptMessage, with __UUID__ replaced by the id of the
// tab's hidden text input (new on every rebuild of the panel: the script then only takes the
// new id). Every 250 ms, and when the page is hidden or shown, the script looks at
//  - the elements marked data-dl-see="name" (the matrices, the torque split), and
//  - the uPlot plots (by their title),
// and counts one as shown when it is laid out (not in a closed folder or an unselected tab),
// inside the window and inside every scrolling box around it, and the page is visible. When
// that set changes it sends it as the input's value: "v1" and one line per name ("title:" and
// the plot's title for a plot). Nothing else: it reads the page, it changes nothing in it.
(() => {
  const uuid = "__UUID__";
  const own = window.__dinamicaSeen;
  if (own) {
    own.uuid = uuid;
    own.last = null;
    own.report();
    return;
  }
  const seen = (window.__dinamicaSeen = { uuid, last: null, report: null });

  function inside(el) {
    if (!el.isConnected) return false;
    if (el.checkVisibility && !el.checkVisibility()) return false;
    const r = el.getBoundingClientRect();
    if (r.width <= 0 || r.height <= 0) return false;
    let top = 0;
    let left = 0;
    let bottom = window.innerHeight;
    let right = window.innerWidth;
    for (let p = el.parentElement; p && p !== document.body; p = p.parentElement) {
      const s = getComputedStyle(p);
      if (s.overflowX === "visible" && s.overflowY === "visible") continue;
      const q = p.getBoundingClientRect();
      top = Math.max(top, q.top);
      left = Math.max(left, q.left);
      bottom = Math.min(bottom, q.bottom);
      right = Math.min(right, q.right);
    }
    return r.bottom > top && r.top < bottom && r.right > left && r.left < right;
  }

  function shown() {
    const names = new Set();
    if (document.visibilityState !== "visible") return names;
    for (const el of document.querySelectorAll("[data-dl-see]")) {
      if (inside(el)) names.add(el.getAttribute("data-dl-see"));
    }
    for (const plot of document.querySelectorAll(".uplot")) {
      const title = plot.querySelector(".u-title");
      if (title && inside(plot)) names.add("title:" + title.textContent);
    }
    return names;
  }

  seen.report = () => {
    const m = window.__viserMutable;
    const viewer = m && (m.current ?? m);
    if (!viewer || typeof viewer.sendMessage !== "function") return;
    const value = ["v1", ...[...shown()].sort()].join("\n").slice(0, 1900);
    if (value === seen.last) return;
    seen.last = value;
    viewer.sendMessage({ type: "GuiUpdateMessage", uuid: seen.uuid, updates: { value } });
  };
  setInterval(seen.report, 250);
  document.addEventListener("visibilitychange", seen.report);
  seen.report();
})();
