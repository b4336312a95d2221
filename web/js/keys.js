// The dashboard's keys (main.js binds them): space pauses or resumes the run shown (the live run,
// else the playhead) whatever has focus — a focused button is not pressed again by it — except in
// a text field and on the form controls whose own key it is (a select, a checkbox, a radio) or
// where a widget took it first (a run list row ticks itself for comparison); g sends the gust
// form; ←/→ step the playhead (shift: 1 s), Home its start, End back to live; p presentation;
// s the sidebar. A command is otherwise sent only by its own button, or Enter in its form.

const isTyping = (t) => !!(t.closest?.('textarea, select, [contenteditable=""], [contenteditable="true"]') ||
  (t.tagName === 'INPUT' && !['range', 'checkbox', 'radio', 'button', 'submit', 'reset'].includes(t.type)));
const ownsSpace = (t) => t.tagName === 'INPUT' && ['checkbox', 'radio'].includes(t.type);

/** app: the page (mode, viewName, trace, playhead, commands, setPresentation); toggleSide(). */
export function bindKeys(app, toggleSide) {
  let swallowUp = false;
  document.addEventListener('keydown', (ev) => {
    if (ev.ctrlKey || ev.metaKey || ev.altKey || ev.defaultPrevented) return;
    const t = ev.target;
    const k = ev.key;
    if (isTyping(t)) return;
    // The Sweeps and Class views have no playhead and no live run in front: only p and s apply.
    if (['sweeps', 'class', 'lessons'].includes(app.viewName) && !['p', 'P', 's', 'S'].includes(k)) return;
    const onControl = t.closest?.('button, a, [role=tab], [role=grid], [tabindex="0"]');
    if (k === ' ') {
      if (ownsSpace(t)) return;
      ev.preventDefault();   // a focused button is not pressed by it
      swallowUp = true;
      if (ev.repeat) return;
      if (app.mode === 'live' && app.playhead.follow) app.commands.shortcut(' ');
      else app.playhead.togglePlay();
    } else if (k === 'g' || k === 'G') {
      if (app.mode === 'live') app.commands.shortcut('g');
    } else if ((k === 'ArrowLeft' || k === 'ArrowRight') && !onControl && app.trace) {
      ev.preventDefault();
      const tr = app.trace;
      const row = tr.length > 1 ? (tr.lastTime - tr.data[0][0]) / (tr.length - 1) : 0.01;
      const dt = ev.shiftKey ? 1 : Math.max(row, 0.01);
      app.playhead.step(k === 'ArrowLeft' ? -dt : dt);
    } else if (k === 'Home' && !onControl && app.trace) {
      ev.preventDefault();
      app.playhead.seek(app.trace.data[0][0]);
    } else if (k === 'End' && !onControl && app.trace) {
      ev.preventDefault();
      app.playhead.goLive();
    } else if (k === 'p' || k === 'P') {
      app.setPresentation(!document.body.classList.contains('presentation'));
    } else if (k === 's' || k === 'S') {
      toggleSide();
    }
  });
  // A button activates on space's keyup: the one whose keydown paused must not also click.
  document.addEventListener('keyup', (ev) => {
    if (ev.key === ' ' && swallowUp) { ev.preventDefault(); swallowUp = false; }
  });
}
