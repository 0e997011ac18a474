import standin_world as W


class QuanserInteractiveLabs:
    def __init__(self):
        W.CALLS.append(("QuanserInteractiveLabs",))

    def open(self, address, timeout=10):
        W.CALLS.append(("open", address, timeout))
        return address == "localhost"

    def destroy_all_spawned_actors(self):
        W.CALLS.append(("destroy_all_spawned_actors",))
        n = len(W.ACTORS)
        W.ACTORS.clear()
        return n

    def close(self):
        W.CALLS.append(("close",))
