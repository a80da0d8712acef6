// Errors are values across stage boundaries (cesium-native's Result): a loader
// never throws into the page, it returns {ok: false, error} naming the object and
// the reason.
export function ok(value, warnings = []) {
  return { ok: true, value, warnings };
}

export function fail(error, warnings = []) {
  return { ok: false, error: String(error), warnings };
}

// Runs fn (sync or async); any exception becomes a failure prefixed with `what`.
export async function attempt(what, fn) {
  try {
    return await fn();
  } catch (err) {
    return fail(`${what}: ${err && err.message ? err.message : err}`);
  }
}
