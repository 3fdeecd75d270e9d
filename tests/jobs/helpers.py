"""A stand-in for a busy pool: jobs wait until the test runs them."""


class DeferredExecutor:
    def __init__(self):
        self.queue = []

    def submit(self, job, done):
        self.queue.append((job, done))

    def run_all(self):
        """Run every queued job, and the jobs their results queue, in order."""
        while self.queue:
            job, done = self.queue.pop(0)
            done(job())
