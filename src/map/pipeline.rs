//! Integration beside the simulation: a map thread traces each frame into its
//! voxel updates (`Tracer`) and applies them to the OctoMap and its mirror,
//! while the caller's thread steps the physics and renders the next frames.
//! Queries wait until every submitted frame is in the map, so results do not
//! depend on timing: the frames go in one at a time, in their order.

use std::sync::mpsc::{channel, sync_channel, Receiver, SyncSender};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;

use octomap_sys::{FrameStats, Tracer, UpdateBatch};

use crate::error::{Error, Result};
use crate::map::Cloud;
use crate::map::Map;

/// A traced frame: for the map, and for the planning map when there is one.
struct Traced {
    fine: UpdateBatch,
    coarse: Option<UpdateBatch>,
}

/// The tracers of the map and of the planning map, with the map's ray settings.
struct Tracers {
    fine: Tracer,
    coarse: Option<Tracer>,
    hit_miss: (f32, f32),
    max_range: f64,
    discretize: bool,
}

impl Tracers {
    fn new(map: &Map) -> Result<Self> {
        Ok(Self {
            fine: Tracer::new(map.resolution())?,
            coarse: map.planning_resolution().map(Tracer::new).transpose()?,
            hit_miss: map.tree.hit_miss_log_odds(),
            max_range: map.max_range_m,
            discretize: map.discretize,
        })
    }

    fn trace(&mut self, cloud: &Cloud) -> Result<(FrameStats, Traced)> {
        let (c, r, d, hm) = (cloud, self.max_range, self.discretize, self.hit_miss);
        let (st, fine) = self.fine.trace(&c.hits, &c.free_ends, c.origin, r, d, hm)?;
        let coarse = match &mut self.coarse {
            Some(t) => Some(t.trace(&c.hits, &c.free_ends, c.origin, r, d, hm)?.1),
            None => None,
        };
        Ok((st, Traced { fine, coarse }))
    }

    /// Traces `cloud` and applies it to `map`: the frame's ray counts and
    /// times, and the updates made.
    fn integrate(&mut self, map: &Mutex<Map>, cloud: &Cloud) -> Result<FrameStats> {
        let (st, mut batch) = self.trace(cloud)?;
        let mut m = map.lock().map_err(|_| Error::Runtime("map lock poisoned".into()))?;
        let applied = apply(&mut m, &mut batch);
        drop(m);
        self.recycle(batch);
        let applied = applied?;
        Ok(FrameStats {
            free_updates: applied.free_updates,
            occupied_updates: applied.occupied_updates,
            update_us: applied.update_us,
            ..st
        })
    }

    fn recycle(&mut self, b: Traced) {
        self.fine.recycle(b.fine);
        if let (Some(t), Some(c)) = (&mut self.coarse, b.coarse) {
            t.recycle(c);
        }
    }

    fn set_threads(&mut self, n: usize) -> Result<()> {
        self.fine.set_threads(n)?;
        if let Some(t) = &mut self.coarse {
            t.set_threads(n)?;
        }
        Ok(())
    }
}

/// What the map thread is asked to do, in order.
enum Job {
    Frame(Cloud),
    TraceThreads(usize),
}

struct Shared {
    map: Mutex<Map>,
    /// Jobs submitted and not yet done, and the map thread's first error.
    state: Mutex<(usize, Option<String>)>,
    done: Condvar,
}

impl Shared {
    fn state(&self) -> MutexGuard<'_, (usize, Option<String>)> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }
}

/// A map fed through the map thread (or synchronously when `threaded` is false).
pub struct PipelinedMap {
    shared: Arc<Shared>,
    tx: Option<SyncSender<Job>>,
    /// The clouds the map thread is done with, for their buffers.
    back: Option<Receiver<Cloud>>,
    worker: Option<JoinHandle<()>>,
    /// Clouds back from the map thread, to copy the next frames into.
    spare: Vec<Cloud>,
    /// The tracers, here when there is no map thread.
    tracers: Option<Tracers>,
    /// Seconds this thread waited for the map thread with the queue full
    /// (inside `integrate`).
    pub send_wait_s: std::cell::Cell<f64>,
    /// Seconds this thread waited in flushes before queries, for the map thread
    /// to take in every submitted frame.
    pub flush_wait_s: std::cell::Cell<f64>,
}

impl PipelinedMap {
    /// Feeds `map` through the pipeline: a map thread when `threaded`, else every frame
    /// is traced and applied in `integrate` itself.
    pub fn new(map: Map, threaded: bool) -> Result<Self> {
        let mut tracers = Tracers::new(&map)?;
        let shared = Arc::new(Shared { map: Mutex::new(map), state: Mutex::new((0, None)), done: Condvar::new() });
        let (tx, back, worker, tracers) = if threaded {
            // two frames in flight at most: the simulation never runs far ahead
            let (tx, rx) = sync_channel::<Job>(2);
            let (back_tx, back) = channel::<Cloud>();
            let s = shared.clone();
            let worker = std::thread::Builder::new()
                .name("map-update".into())
                .spawn(move || {
                    // lowers the pending count even if a job panics, so
                    // that no flush waits for a frame that will never come
                    struct Done<'a>(&'a Shared);
                    impl Drop for Done<'_> {
                        fn drop(&mut self) {
                            let mut st = self.0.state();
                            st.0 = st.0.saturating_sub(1);
                            if std::thread::panicking() {
                                st.1.get_or_insert("the map thread panicked".into());
                            }
                            self.0.done.notify_all();
                        }
                    }
                    for job in rx {
                        let done = Done(&s);
                        let r = match job {
                            Job::Frame(cloud) => {
                                let r = tracers.integrate(&s.map, &cloud).map(|_| ());
                                let _ = back_tx.send(cloud);
                                r
                            }
                            Job::TraceThreads(n) => tracers.set_threads(n),
                        };
                        if let Err(e) = r {
                            s.state().1.get_or_insert(e.to_string());
                        }
                        drop(done);
                    }
                })
                .map_err(|e| Error::Runtime(format!("cannot start the map thread: {e}")))?;
            (Some(tx), Some(back), Some(worker), None)
        } else {
            (None, None, None, Some(tracers))
        };
        Ok(Self {
            shared,
            tx,
            back,
            worker,
            spare: Vec::new(),
            tracers,
            send_wait_s: Default::default(),
            flush_wait_s: Default::default(),
        })
    }

    /// Steps each frame's rays on `n` threads (1: the tracing thread alone). The
    /// same updates for every `n` (a union of shares); worth it where cores are
    /// idle, e.g. one episode on a machine.
    pub fn set_trace_threads(&mut self, n: usize) -> Result<()> {
        if n == 0 {
            return Err(Error::Input("trace threads: expected at least 1".into()));
        }
        match &mut self.tracers {
            Some(t) => t.set_threads(n),
            None => {
                self.submit(Job::TraceThreads(n))?;
                self.flush()
            }
        }
    }

    /// Hands the frame to the map. Without the map thread it is traced and
    /// applied here, and the stats are the frame's; with it, they are zero
    /// (the frame is in the map by the next query).
    pub fn integrate(&mut self, cloud: &Cloud) -> Result<FrameStats> {
        if let Some(t) = &mut self.tracers {
            return t.integrate(&self.shared.map, cloud);
        }
        let mut copy = self.spent_frame();
        // field by field: a derived `clone_from` would allocate anew
        copy.origin = cloud.origin;
        copy.hits.clone_from(&cloud.hits);
        copy.free_ends.clone_from(&cloud.free_ends);
        self.submit(Job::Frame(copy))?;
        Ok(FrameStats::default())
    }

    /// [`integrate`](Self::integrate) without the copy: the frame's buffers
    /// go to the map thread, and `cloud` gets those of a frame it is done
    /// with (stale points, for the next frame to overwrite).
    pub fn integrate_owned(&mut self, cloud: &mut Cloud) -> Result<FrameStats> {
        if self.tracers.is_some() {
            return self.integrate(cloud);
        }
        let mut frame = self.spent_frame();
        std::mem::swap(&mut frame, cloud);
        self.submit(Job::Frame(frame))?;
        Ok(FrameStats::default())
    }

    /// A frame's buffers the map thread is done with (new ones only while
    /// none has come back), so frames allocate nothing.
    fn spent_frame(&mut self) -> Cloud {
        if let Some(b) = &self.back {
            self.spare.extend(b.try_iter());
        }
        self.spare.pop().unwrap_or_default()
    }

    fn submit(&self, job: Job) -> Result<()> {
        let Some(tx) = &self.tx else { return Err(Error::Runtime("the map has no map thread".into())) };
        {
            let mut st = self.shared.state();
            // a frame that failed on the map thread fails the next one at once
            if let Some(e) = &st.1 {
                return Err(Error::Runtime(format!("map update failed: {e}")));
            }
            st.0 += 1;
        }
        let t = std::time::Instant::now();
        let sent = tx.send(job);
        self.send_wait_s.set(self.send_wait_s.get() + t.elapsed().as_secs_f64());
        if sent.is_err() {
            let mut st = self.shared.state();
            st.0 = st.0.saturating_sub(1);
            return Err(Error::Runtime("the map thread stopped".into()));
        }
        Ok(())
    }

    /// Waits until every submitted frame is in the map.
    pub fn flush(&self) -> Result<()> {
        let t = std::time::Instant::now();
        let mut st = self.shared.state();
        while st.0 > 0 {
            if self.worker.as_ref().is_none_or(|w| w.is_finished()) {
                st.1.get_or_insert("the map thread stopped".into());
                break;
            }
            st = self
                .shared
                .done
                .wait_timeout(st, std::time::Duration::from_millis(100))
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
        self.flush_wait_s.set(self.flush_wait_s.get() + t.elapsed().as_secs_f64());
        match &st.1 {
            Some(e) => Err(Error::Runtime(format!("map update failed: {e}"))),
            None => Ok(()),
        }
    }

    /// The map with every submitted frame in it.
    pub fn map(&self) -> Result<MutexGuard<'_, Map>> {
        self.flush()?;
        self.shared.map.lock().map_err(|_| Error::Runtime("map lock poisoned".into()))
    }
}

/// Applies a traced frame to the map and the planning map.
fn apply(m: &mut Map, b: &mut Traced) -> Result<FrameStats> {
    let st = m.apply_batch(&mut b.fine)?;
    if let Some(c) = &mut b.coarse {
        m.apply_planning_batch(c)?;
    }
    Ok(st)
}

impl Drop for PipelinedMap {
    fn drop(&mut self) {
        self.tx.take();
        if let Some(w) = self.worker.take() {
            let _ = w.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{CameraConfig, MapConfig};

    fn map() -> Map {
        let cfg = MapConfig { resolution_m: 0.1, ..MapConfig::default() };
        Map::new(&cfg, &CameraConfig::default()).unwrap()
    }

    /// A small frame: returns on a wall 2 m ahead of the origin.
    fn wall(origin: [f32; 3]) -> Cloud {
        let mut hits = vec![];
        for i in 0..20 {
            for j in 0..10 {
                hits.extend_from_slice(&[origin[0] + 2.0, origin[1] - 1.0 + 0.1 * i as f32, 0.05 + 0.1 * j as f32]);
            }
        }
        Cloud { origin, hits, free_ends: vec![] }
    }

    #[test]
    fn frames_traced_on_the_map_thread_make_the_map_made_here() {
        let (mut threaded, mut serial) =
            (PipelinedMap::new(map(), true).unwrap(), PipelinedMap::new(map(), false).unwrap());
        threaded.set_trace_threads(2).unwrap();
        for k in 0..6 {
            let c = wall([0.3 * k as f32, 0.1 * k as f32, 0.5]);
            threaded.integrate(&c).unwrap();
            assert!(serial.integrate(&c).unwrap().occupied_updates > 0);
        }
        let (a, b) = (threaded.map().unwrap(), serial.map().unwrap());
        assert!(a.tree.num_leaves() > 0);
        let dir = tempfile::tempdir().unwrap();
        let (pa, pb) = (dir.path().join("a.bt"), dir.path().join("b.bt"));
        a.tree.write_binary(&pa).unwrap();
        b.tree.write_binary(&pb).unwrap();
        assert_eq!(std::fs::read(pa).unwrap(), std::fs::read(pb).unwrap());
    }

    #[test]
    fn a_frame_the_map_thread_cannot_trace_fails_the_next_call() {
        let mut m = PipelinedMap::new(map(), true).unwrap();
        let mut bad = wall([0.0, 0.0, 0.5]);
        bad.hits[4] = f32::NAN;
        // handed over: the map thread finds the point, and the next query says so
        m.integrate(&bad).unwrap();
        let e = m.map().err().expect("a NaN point fails the map update").to_string();
        assert!(e.contains("not finite"), "{e}");
        assert!(m.integrate(&wall([0.0, 0.0, 0.5])).is_err(), "and every frame after it");
        assert!(m.set_trace_threads(0).is_err());
    }
}
