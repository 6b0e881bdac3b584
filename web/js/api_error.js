// A refusal by the server, in a module of its own so that the modules without the DOM (the forms'
// bodies, fault_form.js and gain_form.js) can raise one for a field under node --test, where
// api.js (which reads the page's address) cannot be loaded.

/** A refusal by the server (4xx/5xx or a WebSocket "error"), or a transport failure. */
export class ApiError extends Error {
  constructor(message, field = '', status = 0) {
    super(message);
    this.name = 'ApiError';
    this.field = field || '';
    this.status = status;
  }
}
