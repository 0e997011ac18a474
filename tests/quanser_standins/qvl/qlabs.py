"""As Quanser's qvl.qlabs.QuanserInteractiveLabs (python/qvl/qlabs.py:90-131): ``open`` returns
whether it connected (printing a line on a timeout), QLabs listening at standin_world.QLABS_HOST."""

import standin_world as W


class QuanserInteractiveLabs:
    def __init__(self):
        W.CALLS.append(("QuanserInteractiveLabs",))

    def open(self, address, timeout=10):
        W.CALLS.append(("open", address, timeout))
        if address != W.QLABS_HOST:
            print("Connection timeout")  # as qvl: a line, and False
            return False
        return True

    def destroy_all_spawned_actors(self):
        W.CALLS.append(("destroy_all_spawned_actors",))
        n = len(W.ACTORS)
        W.ACTORS.clear()
        return n

    def close(self):
        W.CALLS.append(("close",))
