// The status line (data-testid status): the run being opened, the connection, the last message,
// WebGL availability, as one text.
export class StatusLine {
  constructor(node) {
    this.node = node;
    this.run = '';
    this.conn = '';
    this.msg = '';
    this.level = '';
    this.gl = '';
  }
  set(part, text, level) {
    this[part] = text;
    if (part === 'msg') this.level = level ?? '';
    this.render();
  }
  render() {
    const parts = [this.run, this.conn, this.msg, this.gl].filter(Boolean);
    this.node.textContent = parts.join(' · ') || 'ready';
    const bad = this.level === 'bad' || /lost|reconnecting|unreachable/.test(this.conn);
    this.node.className = `status${bad ? ' bad' : this.level === 'warn' ? ' warn' : ''}`;
    this.node.dataset.conn = this.conn;
  }
}
