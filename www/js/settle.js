// When the comparison rows follow the live result: the rows an intent makes stale (and those a
// drag cancelled) are computed again once the input rests for a moment. While a strip (a
// mode's or the Padé range's) is held they wait for its release: a drag that pauses inside one
// tabular k would otherwise start them and its next move end them (a window's drag ends the
// table's worker), and that work would take the cores from the drag's own updates.

export class Settle {
  /** held(): a strip is held. rows(keys, sensitivity): the table's rows among `keys` (and the
   *  sensitivity rows when `sensitivity`), in the table's order. request(rows): compute them.
   *  staleSensitivity(): the strips' sensitivity shading is stale. */
  constructor({ held, rows, request, staleSensitivity }) {
    Object.assign(this, { held, rows, request, staleSensitivity });
    // rows waiting to be computed again
    this.resume = new Set();
    this.timer = 0;
    // the pause to wait for once the held strip is released (0: none waits)
    this.after = 0;
  }

  /** Rows to compute again at the next rest (a drag cancelled them). */
  add(keys) { for (const k of keys) this.resume.add(k); }

  /** Forget the waiting rows (the table starts over, or its computation was cancelled): none
   *  follows at the next rest. */
  clear() {
    this.resume.clear();
    clearTimeout(this.timer);
    this.timer = 0;
    this.after = 0;
  }

  /** Once the input rests for `ms`, compute these rows and the waiting ones (and the windows'
   *  sensitivity, with `sensitivity`). */
  settle(keys, ms, sensitivity = true) {
    this.add(keys);
    clearTimeout(this.timer);
    this.timer = 0;
    if (sensitivity) {
      this.resume.add('sensitivity');
      this.staleSensitivity();
    }
    if (this.held()) { this.after = ms; return; }
    this.timer = setTimeout(() => this.settled(ms), ms);
  }

  settled(ms) {
    this.timer = 0;
    // a strip grabbed while the timer ran: the rows wait for its release
    if (this.held()) { this.after = ms; return; }
    const rows = this.rows(this.resume, this.resume.has('sensitivity'));
    this.resume.clear();
    this.request(rows);
  }

  /** Rows wait for the input to rest (its timer runs, or a held strip's release). */
  get waiting() { return this.timer !== 0 || this.after > 0; }

  /** A strip was released: the rows a drag held back follow once the input rests. */
  released() {
    if (!this.after) return;
    clearTimeout(this.timer);
    const ms = this.after;
    this.timer = setTimeout(() => this.settled(ms), ms);
    this.after = 0;
  }
}
