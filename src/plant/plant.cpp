// Translation unit anchor for swan::plant; real sources replace it.
namespace swan {}
