// The header's identity corner: in students mode, the name prompt a student fills once
// (POST /api/session; the cookie then remembers them), then "signed in as NAME"; the teacher
// (the token) is named as such.
import { el } from './format.js';
import { join, session } from './session.js';

export class IdentityBox {
  constructor(root, { changed, report }) {
    this.root = root;
    this.changed = changed;
    this.report = report;
  }

  render() {
    const id = session.identity;
    if (id?.kind === 'student') {
      this.root.replaceChildren(el('span', { class: 'who', 'data-testid': 'student-identity', title: `student id ${id.id}` }, `signed in as ${id.name}`));
    } else if (id?.kind === 'teacher' && session.mode !== 'open') {
      this.root.replaceChildren(el('span', { class: 'who teacher', 'data-testid': 'teacher-identity' }, 'teacher'));
    } else if (session.mode === 'students') {
      const name = el('input', { type: 'text', maxlength: '40', placeholder: 'your name', 'data-testid': 'student-name',
        'aria-label': 'your name, shown on your runs', required: true, autocomplete: 'off' });
      const go = el('button', { type: 'submit', class: 'primary', 'data-testid': 'student-join' }, 'Join');
      const form = el('form', { class: 'join' }, name, go);
      form.addEventListener('submit', async (ev) => {
        ev.preventDefault();
        const v = name.value.trim();
        if (!v) { name.focus(); return; }
        go.disabled = true;
        try {
          await join(v);
          this.render();
          this.changed();
        } catch (e) {
          this.report(`join: ${e.message}`, 'bad');
          go.disabled = false;
        }
      });
      this.root.replaceChildren(form);
    } else {
      this.root.replaceChildren();
    }
  }
}
