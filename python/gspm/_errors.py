"""The exceptions gspm raises."""


class Error(Exception):
    """Base of every gspm error."""


class InvalidInput(Error, ValueError):
    """Input the command line refuses (its exit code 2); the message is the CLI's."""


class RunFailed(Error):
    """A run that broke down: its ``cause`` (e.g. ``"tangled-particles"``), the ``time`` of
    the step that broke down, the ``last_good`` state (a dict of arrays), the ``summary``
    (``summary.json``'s content) and the ``files`` ``gspm run`` would have written."""

    def __init__(self, message, *, cause, time, last_good, summary, files):
        super().__init__(message)
        self.cause = cause
        self.time = time
        self.last_good = last_good
        self.summary = summary
        self.files = files
